"""Hindsight labels on hand-built state sequences."""

from __future__ import annotations

import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.datasets.labeling import count_events, hindsight_labels
from lerobot_play.envs.playroom import layout

RED = F.STATE_DIM + 8  # index of button_red in the 19-D state


def _resting_states(n: int) -> np.ndarray:
    s = np.zeros((n, F.FULL_STATE_DIM))
    s[:, 0:3] = layout.HOME_EE_POS
    s[:, 6:8] = 0.04
    s[:, F.STATE_DIM : F.STATE_DIM + 3] = (0.40, -0.12, layout.BLOCK_FLAT_Z)  # block flat on the desk
    return s


def test_one_button_press_is_one_event_and_labels_stay_in_their_episode():
    states = _resting_states(200)
    states[140:150, RED] = 0.012  # pressed during frames 140..149 of episode 1 (frames 100..199)
    episode = np.repeat([0, 1], 100)
    labels = hindsight_labels(states, episode, window=60, start_stride=5, now_stride=2)
    red = [lab for lab in labels if lab.task == "push_red"]
    assert red and all(lab.episode == 1 and 100 <= lab.start < 140 <= lab.end < 150 for lab in red)
    assert {lab.task for lab in labels} == {"push_red"}
    assert count_events(labels, start_stride=5) == {"push_red": 1}


def test_a_press_across_an_episode_boundary_is_not_labelled():
    states = _resting_states(100)
    states[50:, RED] = 0.012
    labels = hindsight_labels(states, np.repeat([0, 1], 50), window=60, start_stride=5, now_stride=2)
    assert not [lab for lab in labels if lab.task == "push_red"]  # episode 1 starts pressed


def test_bad_shapes_are_rejected():
    with pytest.raises(ValueError, match=r"states has shape \(5, 18\)"):
        hindsight_labels(np.zeros((5, 18)), np.zeros(5))
    with pytest.raises(ValueError, match="episode_index has 4 frames"):
        hindsight_labels(np.zeros((5, 19)), np.zeros(4))
