"""``lerobot-play coverage DATASET... [--datasets=[...]] [--output=coverage.png] [--json=coverage.json]``.

State-space coverage of play data (the paper's figure), on any LeRobotDataset with
``observation.environment_state``: the 11 env dims quantised into 10 bins each (8 equal bins between the
human data's min and max, plus one below and one above; :mod:`lerobot_play.coverage`), the cumulative
number of unique cells against hours of data (human first, then each other source on top of the human
data), and each source's new cells per hour. Frames are split by their ``source`` column; the human
frames come from the first dataset that has any (later datasets' human frames are the same play, e.g.
in a merged human + cloned dataset, and are not counted twice). Writes a PNG (curves + rates) and a JSON
report, and prints a table.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.scripts.dataset_args import parse_dataset_command

HUMAN = "human"
"""The source whose min/max define the bins and whose curve comes first."""


@dataclass
class CoverageConfig:
    """Flags of ``lerobot-play coverage`` (datasets may also be given as positional arguments).

    Args:
        datasets: LeRobotDataset roots (``data/``, ``meta/``); with the positional ones, in order.
        output: the PNG to write (``<stem>_rate.png`` gets the new-cells-per-hour bars).
        json: the JSON report (default: the PNG's path with ``.json``).
    """

    datasets: list[str] = field(default_factory=list)
    output: str = "coverage.png"
    json: str = ""


def _label(root: Path, source: str, duplicates: bool) -> str:
    name = root.parent.name if root.name == "dataset" else root.name
    return f"{source} ({name})" if duplicates else source


def load_sources(roots: list[Path]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(human env states, label -> env states of every other source) from the datasets at ``roots``.

    Raises:
        ValueError: when no dataset has human frames, naming the datasets.
    """
    from lerobot_play.rollout.columns import read_columns

    human, parts = None, []
    for root in roots:
        cols = read_columns(root, (F.OBS_ENV_STATE, F.SOURCE_KEY))
        states, sources = cols[F.OBS_ENV_STATE].astype(np.float64), cols[F.SOURCE_KEY].astype(str)
        for source in dict.fromkeys(sources.tolist()):  # first-appearance order
            picked = states[sources == source]
            if source == HUMAN:
                human = picked if human is None else human
            else:
                parts.append((root, source, picked))
    if human is None:
        raise ValueError(
            f"datasets {[str(r) for r in roots]}: no frame has source 'human' (the bin reference)"
        )
    counts: dict[str, int] = {}
    for _, source, _ in parts:
        counts[source] = counts.get(source, 0) + 1
    return human, {_label(root, s, counts[s] > 1): x for root, s, x in parts}


def coverage_report(roots: list[Path], png: Path, json_path: Path) -> list[dict]:
    """Coverage curves of the datasets at ``roots``, split by source: PNG (+ ``_rate.png``) and JSON.

    Returns:
        The curves as JSON dicts (``lerobot_play.coverage.SourceCoverage.to_dict``).
    """
    from lerobot_play.coverage import coverage_curve
    from lerobot_play.pipeline.plots import Series, bar_chart, line_chart

    human, other_states = load_sources([Path(r) for r in roots])
    curves = [c.to_dict() for c in coverage_curve(human, other_states)]
    png, json_path = Path(png), Path(json_path)
    png.parent.mkdir(parents=True, exist_ok=True)
    series = [Series(c["source"], c["hours"], [float(v) for v in c["cells"]]) for c in curves]
    line_chart(series, png, "unique quantised env-state cells vs hours of play", "hours", "cells")
    rates = [(c["source"], c["new_cells_per_hour"]) for c in curves]
    bar_chart(rates, png.with_name(png.stem + "_rate.png"), "new cells per hour of each source", "cells/h")
    json_path.write_text(json.dumps(curves, indent=1))
    return curves


def format_table(curves: list[dict]) -> str:
    """Markdown table: source, hours, cells at its end, new cells, new cells per hour."""
    rows = [
        "| source | hours | cells (cumulative) | new cells | new cells / hour |",
        "|---|---:|---:|---:|---:|",
    ]
    for c in curves:
        hours = c["hours"][-1] - c["hours"][0] if c["source"] != "human" else c["hours"][-1]
        rows.append(
            f"| {c['source']} | {hours:.3f} | {c['cells'][-1]} | {c['new_cells']} | {c['new_cells_per_hour']:.1f} |"
        )
    return "\n".join(rows) + "\n"


def main(argv: list[str]) -> None:
    """Parse positional dataset roots and ``--key=value`` flags; write and print the coverage report."""
    cfg, roots = parse_dataset_command("coverage", CoverageConfig, argv)
    png = Path(cfg.output)
    json_path = Path(cfg.json) if cfg.json else png.with_suffix(".json")
    try:
        curves = coverage_report(roots, png, json_path)
    except ValueError as err:
        sys.exit(f"lerobot-play coverage: {err}")
    print(format_table(curves))
    print(f"wrote {png}, {png.with_name(png.stem + '_rate.png')} and {json_path}")
