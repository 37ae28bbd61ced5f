"""Relabelling play by its task attempts: every frame of a successful attempt gets that attempt's success state.

The scripted operator stores what it was doing at every frame (``behaviour``: a task name, a rest, a tidy,
free play) and which of its behaviours the frame belongs to (``attempt_index``); see
:data:`~lerobot_play.datasets.features.BEHAVIOUR_KEY`. Those columns segment play into attempts. An attempt
at task T that starts at frame s succeeds at the first frame e where T's predicate holds between the states
of s and e; every frame s..e then gets the state at e as its goal. This is the example a goal-conditioned
learner needs (from wherever the attempt began, reach *this* outcome; a median of 105 steps, where the
paper's 32-64-step windows see a task's end in under 10 % of windows), cut out of play by the operator's
own segmentation. It is **not** the paper's relabelling, which uses no annotations: the policy field
``goal_relabelling="attempts"`` says so, and ``"window_end"`` is the paper's.

Frames outside successful attempts (rests, tidies, free play, failed attempts) and datasets without these
columns (cloned and random play, stock ``lerobot-record`` teleoperation) have no attempt goal (-1).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from lerobot_play.datasets.features import ATTEMPT_INDEX_KEY, BEHAVIOUR_KEY
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.tasks import TASK_NAMES, get_task


def attempt_goal_rows(
    states: np.ndarray, behaviour: np.ndarray, attempt: np.ndarray, episode_start: np.ndarray, max_ahead: int
) -> np.ndarray:
    """(N,) per frame, the row where its attempt first satisfies its task's predicate (-1: none, or farther
    than ``max_ahead`` frames).

    Args:
        states: (N, 19) raw states, frames in order.
        behaviour: (N,) the behaviour of each frame (task names for task attempts).
        attempt: (N,) the attempt index of each frame.
        episode_start: (N,) bool, True at each episode's first frame.
        max_ahead: the farthest a goal may lie after its frame.
    """
    if max_ahead < 1:
        raise ValueError(f"max_ahead must be >= 1, got {max_ahead}")
    n = len(states)
    goal = np.full(n, -1, dtype=np.int64)
    if n == 0:
        return goal
    change = np.r_[True, attempt[1:] != attempt[:-1]] | np.asarray(episode_start, dtype=bool)
    starts = np.flatnonzero(change)
    ends = np.r_[starts[1:], n]
    tasks = set(TASK_NAMES)
    for s, e in zip(starts, ends, strict=True):
        if behaviour[s] not in tasks:
            continue
        predicate = get_task(str(behaviour[s])).predicate
        start = SceneState.from_vector(states[s])
        for t in range(s, e):
            if predicate(start, SceneState.from_vector(states[t])):
                goal[s : t + 1] = t
                break
    frame = np.arange(n)
    goal[(goal >= 0) & (goal - frame > max_ahead)] = -1
    return goal


def read_attempt_columns(
    meta: Any, first_index: int, num_frames: int
) -> tuple[np.ndarray, np.ndarray] | None:
    """``behaviour`` and ``attempt_index`` (N,) of a local dataset's frames in index order, or None when the
    dataset has no such columns (its producer had no behaviours)."""
    if BEHAVIOUR_KEY not in meta.features or ATTEMPT_INDEX_KEY not in meta.features:
        return None
    episodes = meta.episodes
    pairs = sorted(set(zip(episodes["data/chunk_index"], episodes["data/file_index"], strict=True)))
    files = [Path(meta.root) / meta.data_path.format(chunk_index=c, file_index=f) for c, f in pairs]
    names = ["index", BEHAVIOUR_KEY, ATTEMPT_INDEX_KEY]
    table = pa.concat_tables([pq.read_table(path, columns=names) for path in files])
    order = np.argsort(table.column("index").to_numpy(), kind="stable")
    index = table.column("index").to_numpy()[order]
    if len(index) != num_frames or int(index[0]) != first_index:
        raise ValueError(
            f"dataset at {meta.root}: {len(index)} frames from index {int(index[0])} in its behaviour columns, "
            f"expected {num_frames} from {first_index}"
        )
    behaviour = np.asarray(table.column(BEHAVIOUR_KEY).to_pylist(), dtype=object)[order]
    attempt = table.column(ATTEMPT_INDEX_KEY).to_numpy()[order]
    return behaviour, attempt
