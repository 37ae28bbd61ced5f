"""A blocked move gives up after its stall window, with and without hand tremor (the play operator's attempts
run with tremor; before COMMANDED_TREMORS they waited for max_steps whenever the wrist or the hand was stuck)."""

from __future__ import annotations

import numpy as np
import pytest

from lerobot_play.envs.playroom.solvers import motion as M

HAND = np.array([0.40, -0.10, 0.20])


def _agent_pos(yaw: float) -> np.ndarray:
    return np.array([*HAND, 0.0, 0.0, yaw, 0.02, 0.02])


def _run_stuck_wrist(tremor: float, max_steps: int = 120) -> tuple[int, bool]:
    """Turn the gripper from -0.6 to 0 rad at the hand's position while the wrist stays at -0.5 rad (a wrist
    that cannot follow); returns (steps taken, move_to's result)."""
    mover = M.Mover(rng=np.random.default_rng(0), tremor=tremor)
    mover.sync(_agent_pos(-0.6), reset=True)
    motion = mover.move_to(HAND, yaw=0.0, max_steps=max_steps)
    steps = 0
    try:
        while True:
            next(motion)
            steps += 1
            mover.sync(_agent_pos(-0.5))
    except StopIteration as stop:
        return steps, stop.value


@pytest.mark.parametrize("tremor", [0.0, 0.0004, 0.0012])
def test_a_stuck_wrist_stalls_out_with_or_without_tremor(tremor):
    steps, reached = _run_stuck_wrist(tremor)
    assert reached is False
    # the yaw target needs ceil(0.6 / (YAW_RATE * DT)) steps to arrive, then STALL_STEPS without progress
    turn = int(np.ceil(0.6 / (M.YAW_RATE * M.DT)))
    assert steps <= turn + M.STALL_STEPS + 2, steps


def test_a_free_hand_still_arrives_with_tremor():
    mover = M.Mover(rng=np.random.default_rng(1), tremor=0.0012)
    mover.sync(_agent_pos(0.0), reset=True)
    goal = HAND + np.array([0.05, 0.0, 0.0])
    motion = mover.move_to(goal)
    try:
        for _ in range(200):
            next(motion)
            mover.sync(np.array([*mover.target, 0.0, 0.0, 0.0, 0.02, 0.02]))  # an arm that follows exactly
    except StopIteration as stop:
        assert stop.value is True
    else:
        pytest.fail("move_to never finished")
    assert np.linalg.norm(mover.ee - goal) < M.ARRIVE_TOL
