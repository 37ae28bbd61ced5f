"""Hindsight task labels of play data.

- :func:`hindsight_labels` slides windows over each episode's 19-D states and asks
  ``tasks.achieved_tasks(start, now)`` at the steps of every window, as the paper's hindsight relabelling
  does: a :class:`Label` says "from frame ``start`` the task was achieved at frame ``end``".
  :func:`count_events` merges the overlapping windows of one occurrence into one event.
- :func:`load_play_arrays` reads the needed columns of a LeRobotDataset straight from its Arrow table
  (fast; no per-item decoding).

The coverage measure of play data is :mod:`lerobot_play.analysis.coverage`; ``lerobot-play play-stats``
reports task events and coverage per source.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F

WINDOW_STEPS = 300
"""Longest start-to-success span a label may cover (steps; 10 s at 30 Hz: a grasp-carry-place task takes 6-9 s)."""
START_STRIDE = 15
"""Steps between window starts."""
NOW_STRIDE = 3
"""Steps between the frames checked inside a window."""


@dataclass(frozen=True)
class Label:
    """Task ``task`` achieved between frames ``start`` and ``end`` (dataset-global indices) of ``episode``."""

    episode: int
    start: int
    end: int
    task: str


def hindsight_labels(
    states: np.ndarray,
    episode_index: np.ndarray,
    window: int = WINDOW_STEPS,
    start_stride: int = START_STRIDE,
    now_stride: int = NOW_STRIDE,
) -> list[Label]:
    """Every (window start, task) whose predicate holds at some checked frame of the window.

    Args:
        states: (N, 19) full states (robot 8 + environment 11), frames in dataset order.
        episode_index: (N,) episode of each frame; windows never cross episodes.
        window: maximum span in steps.
        start_stride: steps between window starts.
        now_stride: steps between checked frames inside a window.

    Returns:
        Labels sorted by start frame; ``end`` is the first checked frame where the task holds.
    """
    from lerobot_play.envs.playroom.state import SceneState
    from lerobot_play.envs.playroom.tasks import TASKS

    states = np.asarray(states, dtype=np.float64)
    if states.ndim != 2 or states.shape[1] != F.FULL_STATE_DIM:
        raise ValueError(f"states has shape {states.shape}, expected (N, {F.FULL_STATE_DIM})")
    episode_index = np.asarray(episode_index).reshape(-1)
    if episode_index.shape[0] != states.shape[0]:
        raise ValueError(f"episode_index has {episode_index.shape[0]} frames, states has {states.shape[0]}")
    cache: dict[int, SceneState] = {}

    def snap(i: int) -> SceneState:
        if i not in cache:
            cache[i] = SceneState.from_vector(states[i])
        return cache[i]

    labels: list[Label] = []
    bounds = np.flatnonzero(np.diff(episode_index)) + 1
    for lo, hi in zip(np.r_[0, bounds], np.r_[bounds, len(states)], strict=True):
        for t in range(int(lo), int(hi) - 1, start_stride):
            start = snap(t)
            found: set[str] = set()
            for now_i in range(t + now_stride, min(t + window, int(hi) - 1) + 1, now_stride):
                now = snap(now_i)
                for task in TASKS:
                    if task.name not in found and task.predicate(start, now):
                        found.add(task.name)
                        labels.append(Label(int(episode_index[t]), t, now_i, task.name))
        cache.clear()
    return labels


def count_events(labels: list[Label], start_stride: int = START_STRIDE) -> Counter:
    """Occurrences per task: runs of consecutive window starts that label the same task count once."""
    events: Counter = Counter()
    last_start: dict[tuple[int, str], int] = {}
    for lab in sorted(labels, key=lambda x: (x.task, x.episode, x.start)):
        key = (lab.episode, lab.task)
        if key not in last_start or lab.start - last_start[key] > start_stride:
            events[lab.task] += 1
        last_start[key] = lab.start
    return events


def load_play_arrays(root: str | Path, repo_id: str = "local/play") -> dict[str, np.ndarray]:
    """``states`` (N, 19), ``env_states`` (N, 11), ``actions`` (N, 8), ``episode_index`` (N,) of a dataset."""
    from lerobot.datasets import LeRobotDataset

    table = LeRobotDataset(repo_id, root=root, video_backend="pyav").hf_dataset.data.table

    def column(name: str) -> np.ndarray:
        return np.asarray(table.column(name).to_pylist(), dtype=np.float64)

    robot, env = column(F.OBS_STATE), column(F.OBS_ENV_STATE)
    return {
        "states": np.concatenate([robot, env], axis=1),
        "env_states": env,
        "actions": column(F.ACTION),
        "episode_index": table.column("episode_index").to_numpy(),
    }
