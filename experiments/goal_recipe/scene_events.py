"""Relabelling play by its scene changes (an experiment; it did worse than the paper's relabelling, see
``probe.py --goal=event``): every frame's goal is the peak of the next change of the scene.

Play is a sequence of things done to the scene (a drawer opened, the block carried, a button pressed),
separated by arm motion that changes nothing. The paper's hindsight relabelling (the state 32-64 steps
later) mostly sees the second kind: in scripted play half of all 32-64-step windows show no scene change
at all, and an attempt takes a median of 105 steps from its start to its task's predicate. This module
cuts play at its scene changes without any task knowledge (no predicates, no operator annotations), so it
applies alike to human, cloned and random play:

1. A frame *moves the scene* when any environment feature of :func:`~.state_encoding.encode_state` (block
   position in decimetres, block orientation features, fixtures by their travel) changes by more than
   :data:`MOTION_EPS` to the next frame.
2. Moving frames less than :data:`MERGE_GAP` still frames apart form one *scene event*.
3. An event whose largest change from its first frame exceeds :data:`MIN_CHANGE` counts; its *peak* is
   the frame of that largest change (a pressed button at its deepest, a drawer at its final opening, the
   block at rest where it was put).
4. Every frame gets as goal the peak of the first counted event whose peak lies after it, when that peak is
   at most ``max_ahead`` frames away and in the same episode; otherwise it has none (-1), and the policy
   falls back to the paper's hindsight goal.
"""

from __future__ import annotations

import numpy as np
import torch

from lerobot_play.policies.common.state_encoding import ENV_FEATURES, encode_state

MOTION_EPS = 0.005
"""Change of an encoded environment feature per frame above which the scene moves (0.5 mm of block travel,
~0.3 degrees of its axis, 0.5 % of a fixture's travel)."""
MERGE_GAP = 10
"""Still frames (1/3 s) that may separate the moving frames of one scene event."""
MIN_CHANGE = 0.25
"""Largest change of one encoded environment feature from the event's first frame for it to count (2.5 cm of
block travel, ~15-30 degrees of its axis, a quarter of a fixture's travel)."""


def scene_features(states: np.ndarray) -> np.ndarray:
    """(N, 15) the encoded environment features of raw 19-D states (N, 19)."""
    encoded = encode_state(torch.as_tensor(np.asarray(states, dtype=np.float64)))
    return encoded[:, ENV_FEATURES].numpy()


def scene_event_peaks(features: np.ndarray, episode_start: np.ndarray) -> np.ndarray:
    """Rows of the peaks of the counted scene events, sorted.

    Args:
        features: (N, F) encoded environment features, frames in order.
        episode_start: (N,) bool, True at each episode's first frame (events never span two episodes).
    """
    n = len(features)
    if n < 2:
        return np.zeros(0, dtype=np.int64)
    step = np.abs(np.diff(features, axis=0)).max(axis=1)  # (N-1,) change from frame t to t+1
    moving = (step > MOTION_EPS) & ~episode_start[1:]
    rows = np.flatnonzero(moving)
    if len(rows) == 0:
        return np.zeros(0, dtype=np.int64)
    episode = np.cumsum(episode_start) - 1
    split = (np.diff(rows) > MERGE_GAP) | (episode[rows[1:]] != episode[rows[:-1]])
    starts = np.r_[rows[0], rows[1:][split]]
    ends = np.r_[rows[:-1][split], rows[-1]] + 1  # the frame after the last moving transition
    peaks = []
    for a, b in zip(starts, ends, strict=True):
        change = np.abs(features[a : b + 1] - features[a]).max(axis=1)  # (b - a + 1,)
        if change.max() > MIN_CHANGE:
            peaks.append(a + int(change.argmax()))
    return np.asarray(peaks, dtype=np.int64)


def next_event_goal_rows(states: np.ndarray, episode_start: np.ndarray, max_ahead: int) -> np.ndarray:
    """(N,) per frame, the row of the next scene event's peak after it (-1: none within ``max_ahead`` frames
    in its episode). ``states``: (N, 19) raw; ``episode_start``: (N,) bool."""
    if max_ahead < 1:
        raise ValueError(f"max_ahead must be >= 1, got {max_ahead}")
    states = np.asarray(states)
    episode_start = np.asarray(episode_start, dtype=bool)
    n = len(states)
    peaks = scene_event_peaks(scene_features(states), episode_start)
    frame = np.arange(n)
    slot = np.searchsorted(peaks, frame, side="right")  # the first peak strictly after each frame
    goal = np.full(n, -1, dtype=np.int64)
    has = slot < len(peaks)
    goal[has] = peaks[slot[has]]
    episode = np.cumsum(episode_start) - 1
    ok = has & (goal - frame <= max_ahead)
    ok[has] &= episode[goal[has]] == episode[frame[has]]
    goal[~ok] = -1
    return goal
