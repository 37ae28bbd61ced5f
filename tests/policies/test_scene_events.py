"""Scene-event relabelling: goals at the peak of the next change of the scene, windows cut there."""

import numpy as np
import pytest
import torch

from lerobot_play.policies.common.scene_events import next_event_goal_rows, scene_event_peaks, scene_features
from lerobot_play.policies.common.windows import FrameTable

DRAWER = 15  # index of the drawer in the 19-D state


def _still_scene(n: int) -> np.ndarray:
    states = np.zeros((n, 19))
    states[:, 0:3] = (0.4, 0.0, 0.25)
    states[:, 8:11] = (0.45, 0.1, 0.025)
    return states


def _episode_start(n: int, starts=(0,)) -> np.ndarray:
    out = np.zeros(n, dtype=bool)
    out[list(starts)] = True
    return out


def test_a_drawer_opening_is_one_event_peaking_where_it_stops():
    states = _still_scene(100)
    states[40:60, DRAWER] = np.linspace(0.0, 0.12, 20)  # opened over 20 frames, then left open
    states[60:, DRAWER] = 0.12
    peaks = scene_event_peaks(scene_features(states), _episode_start(100))
    assert peaks.tolist() == [59]
    goal = next_event_goal_rows(states, _episode_start(100), max_ahead=240)
    assert (goal[:59] == 59).all()  # every frame before the peak, arm motion or not
    assert (goal[59:] == -1).all()  # nothing changes after it


def test_a_button_press_peaks_at_its_deepest_and_small_jitter_is_no_event():
    states = _still_scene(80)
    states[10:15, 19 - 3] = [0.003, 0.006, 0.009, 0.004, 0.0]  # red button down and back up
    states[50:52, 8] += 0.0008  # the block nudged by 0.8 mm: moving, but far below MIN_CHANGE
    peaks = scene_event_peaks(scene_features(states), _episode_start(80))
    assert peaks.tolist() == [12]


def test_goals_stay_in_their_episode_and_within_max_ahead():
    states = _still_scene(120)
    states[100:110, DRAWER] = np.linspace(0.0, 0.1, 10)
    states[110:, DRAWER] = 0.1
    start = _episode_start(120, starts=(0, 60))
    goal = next_event_goal_rows(states, start, max_ahead=30)
    assert (goal[:60] == -1).all()  # the event is in the next episode
    assert (goal[60:79] == -1).all() and (goal[79:109] == 109).all()  # at most 30 ahead
    with pytest.raises(ValueError, match="max_ahead must be >= 1"):
        next_event_goal_rows(states, start, max_ahead=0)


def test_windows_are_cut_at_their_relabelled_goal():
    n = 50
    columns = {"x": torch.arange(n, dtype=torch.float32).unsqueeze(1)}
    table = FrameTable(columns, torch.full((n,), n, dtype=torch.long))
    goal_rows = torch.full((n,), -1, dtype=torch.long)
    goal_rows[0:20] = 19  # frames 0..19 lead to an event peaking at 19
    goal_rows[20:30] = 45  # frames 20..29 to one at 45, beyond a 10-step window
    starts = torch.tensor([0, 15, 19, 22, 35])
    win = table.windows(starts, 10, 10, goal_rows=goal_rows)
    assert win.lengths.tolist() == [10, 5, 1, 10, 10]
    assert win.ahead["x"].squeeze(1).tolist() == [19, 19, 19, 45, 44]  # the goal, or the window end


def test_attempt_goals_are_the_first_state_where_the_task_holds():
    from lerobot_play.policies.common.attempt_goals import attempt_goal_rows

    states = _still_scene(60)
    states[10:30, DRAWER] = np.linspace(0.0, 0.14, 20)  # open_drawer: open above 0.10 from frame 25 on
    states[30:, DRAWER] = 0.14
    behaviour = np.array(["rest"] * 5 + ["open_drawer"] * 35 + ["close_drawer"] * 20, dtype=object)
    attempt = np.array([0] * 5 + [1] * 35 + [2] * 20)
    goal = attempt_goal_rows(states, behaviour, attempt, _episode_start(60), max_ahead=240)
    first_open = int(np.flatnonzero(states[:, DRAWER] > 0.10)[0])
    assert (goal[:5] == -1).all()  # a rest is no task attempt
    assert (goal[5 : first_open + 1] == first_open).all() and (goal[first_open + 1 : 40] == -1).all()
    assert (goal[40:] == -1).all()  # close_drawer never succeeds here
    near = attempt_goal_rows(states, behaviour, attempt, _episode_start(60), max_ahead=10)
    assert (near[5 : first_open - 10] == -1).all() and (
        near[first_open - 10 : first_open + 1] == first_open
    ).all()
