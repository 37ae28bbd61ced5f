"""``lerobot-play play-stats DATASET... [--datasets=[...]] [--json=stats.json] [--markdown=stats.md]``.

"Does it play?" in numbers, for any play datasets (human, cloned, random, or merged ones): frames are split
by their per-frame ``source`` column, and for each source the command reports

- how many task predicates fire per minute of play: the hindsight labels of
  :func:`lerobot_play.datasets.labeling.hindsight_labels` (10 s windows), merged into events by
  :func:`~lerobot_play.datasets.labeling.count_events`, per task and in total;
- which of the 18 tasks occur at least once;
- the quantised-cell coverage of the 11 env dims (10 bins, edges from the human data's min/max:
  :class:`lerobot_play.analysis.coverage.Quantizer`), per source and cumulative human -> each other source
  (:func:`lerobot_play.analysis.coverage.coverage_curve`).

Human frames come from the first dataset that has any (a merged human + cloned dataset repeats the same
human play); with no human frames at all, the first source found is the bin reference instead.
"""

from __future__ import annotations

import json
import sys
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.datasets.provenance import check_predicate_version
from lerobot_play.scripts.dataset_args import parse_dataset_command

HUMAN = "human"
"""The source whose min/max define the coverage bins and which comes first in the cumulative count."""
EPISODE_KEY = "episode_index"
"""LeRobot's per-frame episode column: hindsight windows never cross it."""
FRAMES_PER_MINUTE = 60 * F.FPS
"""Frames in one minute of play at ``features.FPS`` (30 Hz)."""


@dataclass
class PlayStatsConfig:
    """Flags of ``lerobot-play play-stats`` (datasets may also be given as positional arguments).

    Args:
        datasets: LeRobotDataset roots (``data/``, ``meta/``); with the positional ones, in order.
        json: write the full report (events per task, coverage curves) to this JSON file.
        markdown: write the printed tables to this file as well.
    """

    datasets: list[str] = field(default_factory=list)
    json: str = ""
    markdown: str = ""


@dataclass(frozen=True)
class SourcePlay:
    """The frames of one source of one dataset, in dataset order.

    Attributes:
        label: the source (``human``, ``cloned``, ...), with the dataset's name when sources repeat.
        states: (N, 19) full states (robot 8 ++ environment 11).
        episode_index: (N,) episode of each frame.
    """

    label: str
    states: np.ndarray
    episode_index: np.ndarray

    @property
    def minutes(self) -> float:
        """Minutes of play at 30 Hz."""
        return len(self.states) / FRAMES_PER_MINUTE

    @property
    def env_states(self) -> np.ndarray:
        """(N, 11) environment part of the states."""
        return self.states[:, F.STATE_DIM :]


@dataclass(frozen=True)
class SourceStats:
    """Task events and coverage of one source.

    Attributes:
        label: the source label.
        minutes: minutes of play.
        episodes: number of episodes.
        events: task name -> number of occurrences (hindsight events).
        cells: unique quantised env cells this source occupies on its own (human bins).
    """

    label: str
    minutes: float
    episodes: int
    events: Counter
    cells: int

    def per_minute(self, task: str | None = None) -> float:
        """Events per minute of one task, or of all tasks together."""
        n = sum(self.events.values()) if task is None else self.events.get(task, 0)
        return n / self.minutes if self.minutes > 0 else 0.0

    def tasks_seen(self) -> list[str]:
        """Tasks that occur at least once, in the canonical order."""
        from lerobot_play.envs.playroom.tasks import TASK_NAMES

        return [name for name in TASK_NAMES if self.events.get(name, 0) > 0]

    def to_dict(self) -> dict:
        """JSON form."""
        return {
            "source": self.label,
            "minutes": round(self.minutes, 4),
            "episodes": self.episodes,
            "events": dict(sorted(self.events.items())),
            "events_per_minute": round(self.per_minute(), 4),
            "tasks_seen": self.tasks_seen(),
            "cells": self.cells,
        }


def load_play(roots: list[Path]) -> list[SourcePlay]:
    """The frames of every source of the datasets at ``roots``, human first.

    Raises:
        ValueError: naming a dataset without the needed columns (from ``read_columns``) or with no frames.
    """
    from lerobot_play.rollout.columns import read_columns

    found: list[tuple[Path, str, np.ndarray, np.ndarray]] = []
    human_seen = False
    for root in roots:
        check_predicate_version(root, "play-stats")  # its task events come from today's predicates
        cols = read_columns(root, (F.OBS_STATE, F.OBS_ENV_STATE, EPISODE_KEY, F.SOURCE_KEY))
        if len(cols[EPISODE_KEY]) == 0:
            raise ValueError(f"dataset {root}: expected at least one frame, got 0")
        states = np.concatenate([cols[F.OBS_STATE], cols[F.OBS_ENV_STATE]], axis=1).astype(np.float64)
        sources = cols[F.SOURCE_KEY].astype(str)
        for source in dict.fromkeys(sources.tolist()):  # first-appearance order
            if source == HUMAN and human_seen:
                continue  # the same human play again (e.g. a merged human + cloned dataset)
            human_seen |= source == HUMAN
            pick = sources == source
            found.append((root, source, states[pick], cols[EPISODE_KEY][pick]))
    repeats = Counter(source for _, source, _, _ in found)
    labels = _unique(
        [_label(root, source) if repeats[source] > 1 else source for root, source, _, _ in found]
    )
    plays = [
        SourcePlay(label, states, episodes)
        for label, (_, _, states, episodes) in zip(labels, found, strict=True)
    ]
    return sorted(plays, key=lambda p: p.label != HUMAN)  # stable: human first, others in order


def _unique(labels: list[str]) -> list[str]:
    """The labels, each one that still repeats (e.g. two runs' ``shard-00000``) numbered ``#1``, ``#2``, ..."""
    counts = Counter(labels)
    seen: Counter[str] = Counter()
    out: list[str] = []
    for label in labels:
        if counts[label] > 1:
            seen[label] += 1
            label = f"{label} #{seen[label]}"
        out.append(label)
    return out


def _label(root: Path, source: str) -> str:
    name = root.parent.name if root.name == "dataset" else root.name
    return f"{source} ({name})"


def play_stats(plays: list[SourcePlay]) -> tuple[list[SourceStats], list[dict]]:
    """Hindsight task events and coverage of each source.

    Args:
        plays: the sources, the bin reference (human, or else the first) first.

    Returns:
        One :class:`SourceStats` per source, and the cumulative coverage curves (reference first, then
        each other source on top of the reference alone) as ``SourceCoverage.to_dict()`` dicts.
    """
    from lerobot_play.analysis.coverage import Quantizer, count_cells, coverage_curve
    from lerobot_play.datasets.labeling import count_events, hindsight_labels

    if not plays:
        raise ValueError("play_stats: expected at least one source, got none")
    reference = plays[0]
    quantizer = Quantizer.from_reference(reference.env_states)
    stats = [
        SourceStats(
            label=p.label,
            minutes=p.minutes,
            episodes=len(np.unique(p.episode_index)),
            events=count_events(hindsight_labels(p.states, p.episode_index)),
            cells=count_cells(quantizer.cells(p.env_states)),
        )
        for p in plays
    ]
    others = {p.label: p.env_states for p in plays[1:]}
    curves = [c.to_dict() for c in coverage_curve(reference.env_states, others)]
    return stats, curves


def format_tables(stats: list[SourceStats], curves: list[dict]) -> str:
    """Markdown: task x source events per minute (counts), tasks seen, and coverage."""
    from lerobot_play.datasets.labeling import WINDOW_STEPS
    from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION, TASK_NAMES

    head = "| task | " + " | ".join(f"{s.label} /min (n)" for s in stats) + " |"
    lines = [head, "|---|" + "---:|" * len(stats)]
    for task in TASK_NAMES:
        cells = [f"{s.per_minute(task):.3f} ({s.events.get(task, 0)})" for s in stats]
        lines.append(f"| {task} | " + " | ".join(cells) + " |")
    totals = [f"**{s.per_minute():.3f} ({sum(s.events.values())})**" for s in stats]
    lines.append("| **all tasks** | " + " | ".join(totals) + " |")
    lines.append(
        "| tasks that occur at least once | "
        + " | ".join(f"**{len(s.tasks_seen())}/{len(TASK_NAMES)}**" for s in stats)
        + " |"
    )
    lines.append(
        "| minutes of play (episodes) | "
        + " | ".join(f"{s.minutes:.1f} ({s.episodes})" for s in stats)
        + " |"
    )
    lines += ["", f"Task predicates: {PREDICATE_VERSION}; hindsight windows of {WINDOW_STEPS} steps."]
    lines += ["", f"Coverage (11 env dims x 10 bins, edges from {stats[0].label}'s min/max):", ""]
    lines += [
        "| source | minutes | cells on its own | cumulative cells | new cells on top of "
        f"{stats[0].label} | new cells / hour |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for s, c in zip(stats, curves, strict=True):
        new = "" if c is curves[0] else str(c["new_cells"])
        lines.append(
            f"| {s.label} | {s.minutes:.1f} | {s.cells} | {c['cells'][-1]} | {new} | "
            f"{c['new_cells_per_hour']:.1f} |"
        )
    missing = [(s.label, [t for t in TASK_NAMES if t not in s.tasks_seen()]) for s in stats]
    lines += [""] + [f"- {label}: never occurs: {', '.join(m) or '(none)'}" for label, m in missing]
    return "\n".join(lines) + "\n"


def main(argv: list[str]) -> None:
    """Parse positional dataset roots and ``--key=value`` flags; print (and write) the play statistics."""
    cfg, roots = parse_dataset_command("play-stats", PlayStatsConfig, argv)
    try:
        stats, curves = play_stats(load_play(roots))
    except ValueError as err:
        sys.exit(f"lerobot-play play-stats: {err}")
    text = format_tables(stats, curves)
    print(text)
    if cfg.markdown:
        Path(cfg.markdown).write_text(text)
    if cfg.json:
        from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION

        report = {
            "predicates": PREDICATE_VERSION,
            "sources": [s.to_dict() for s in stats],
            "coverage": curves,
        }
        Path(cfg.json).write_text(json.dumps(report, indent=1))
