"""Hindsight task labels and state-space coverage of play data.

- :func:`hindsight_labels` slides windows over each episode's 19-D states and asks
  ``tasks.achieved_tasks(start, now)`` at the steps of every window, as the paper's hindsight relabelling
  does: a :class:`Label` says "from frame ``start`` the task was achieved at frame ``end``".
  :func:`count_events` merges the overlapping windows of one occurrence into one event.
- :func:`coverage_cells` is the paper's coverage measure: each of the 11 environment dims quantised into
  10 bins (8 equal bins between a reference min and max, plus one below and one above), counting the
  unique occupied cells.
- :func:`load_play_arrays` reads the needed columns of a LeRobotDataset straight from its Arrow table
  (fast; no per-item decoding).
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
INNER_BINS = 8
"""Equal-width bins between the reference min and max of each dim (plus one below, one above)."""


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


def coverage_cells(
    env_states: np.ndarray, low: np.ndarray | None = None, high: np.ndarray | None = None
) -> int:
    """Number of unique occupied cells of the quantised environment state.

    Args:
        env_states: (N, 11) environment states.
        low, high: reference min/max per dim (default: the data's own), e.g. those of human play when
            measuring how much new space cloned play covers.
    """
    return len(np.unique(quantize(env_states, low, high), axis=0))


def quantize(
    env_states: np.ndarray, low: np.ndarray | None = None, high: np.ndarray | None = None
) -> np.ndarray:
    """(N, D) int8 bin indices in 0..9: 0 below ``low``, 1..8 the equal bins, 9 above ``high``."""
    x = np.asarray(env_states, dtype=np.float64)
    if x.ndim != 2:
        raise ValueError(f"env_states has shape {x.shape}, expected (N, D)")
    low = x.min(axis=0) if low is None else np.asarray(low, dtype=np.float64)
    high = x.max(axis=0) if high is None else np.asarray(high, dtype=np.float64)
    width = np.where(high > low, (high - low) / INNER_BINS, 1.0)
    inner = np.clip(np.floor((x - low) / width), 0, INNER_BINS - 1) + 1
    bins = np.where(x < low, 0, np.where(x > high, INNER_BINS + 1, inner))
    return bins.astype(np.int8)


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


def breadth_report(root: str | Path, repo_id: str = "local/play") -> str:
    """A text report of a play dataset: minutes, task occurrences (hindsight) and env-state coverage.

    Run: ``python -c "from lerobot_play.datasets.labeling import breadth_report as b; print(b('DIR'))"``.
    """
    from lerobot_play.envs.playroom.tasks import TASK_NAMES

    arrays = load_play_arrays(root, repo_id)
    events = count_events(hindsight_labels(arrays["states"], arrays["episode_index"]))
    minutes = len(arrays["states"]) / F.FPS / 60
    lines = [f"{root}: {minutes:.1f} min, {len(np.unique(arrays['episode_index']))} episodes"]
    lines += [f"  {name:<20} {events.get(name, 0):>5}" for name in TASK_NAMES]
    lines.append(f"  tasks seen: {sum(1 for n in TASK_NAMES if events.get(n))}/{len(TASK_NAMES)}")
    lines.append(f"  coverage_cells={coverage_cells(arrays['env_states'])} (10 bins x 11 env dims)")
    return "\n".join(lines)
