"""Goal relabelling by task attempts, and training windows cut at their relabelled goal."""

import numpy as np
import torch

from lerobot_play.policies.common.attempt_goals import attempt_goal_rows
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
    assert win.goal["x"].squeeze(1).tolist() == [19, 19, 19, 45, 44]  # the goal, or the window end


def test_attempt_goals_are_the_first_state_where_the_task_holds():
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
