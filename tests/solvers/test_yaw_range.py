"""Wrist turns stay inside the wrist's range: a turn whose short way passes +-pi goes the long way.

Yaw is measured from home and the wrist stops at +-2.9 rad. Before operator v4 the Mover's target yaw took
the short way through +-pi while the hand stayed at the joint limit, so a grasp that began with the wrist
turned far one way closed up to ~45 degrees off the block's faces and missed (in 32 minutes of scripted
play, 1 of 20 grasp_flat attempts succeeded; from a fresh start with the wrist at home, 20 of 20).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.solvers import make_solver, scene_from_obs
from lerobot_play.envs.playroom.solvers.common import closing_yaw, grasp_axis
from lerobot_play.envs.playroom.solvers.motion import Mover

RATE = 2.0


@pytest.mark.parametrize(
    ("yaw", "goal", "direction"),
    [(2.12, -1.13, -1), (-2.5, 2.5, 1), (0.3, -0.2, -1), (-0.4, 0.6, 1), (2.9, 3.05, 1), (3.05, -3.05, -1)],
)
def test_turn_never_passes_pi(yaw, goal, direction):
    mover = Mover()
    mover.yaw = yaw
    step = mover._yaw_step(goal, RATE)
    assert math.copysign(1.0, step) == direction
    for _ in range(400):
        mover.yaw += mover._yaw_step(goal, RATE)
        assert abs(mover.yaw) <= math.pi + 1e-12
    assert abs(mover.yaw - goal) < 1e-9


def _grasp_after_turn(seed: int) -> bool | None:
    """Turn the wrist to the far side of the block's closing yaw, then grasp; None if the start is unsuited."""
    env = PlayroomEnv(task="grasp_flat", max_episode_steps=500)
    obs, _ = env.reset(seed=seed)
    scene = scene_from_obs(obs)
    goal = closing_yaw(grasp_axis(scene), scene.block_pos[:2])
    if abs(goal) < 0.9:
        return None
    far = goal - math.copysign(math.pi + 0.4, goal)  # the short way from here to the goal passes +-pi
    wrist = Mover(np.random.default_rng(seed))
    wrist.sync(scene.to_vector()[:8], reset=True)
    for action in wrist.turn_to(far, max_steps=120):
        obs, *_ = env.step(action)
        wrist.sync(scene_from_obs(obs).to_vector()[:8])
    return _grasp_taking_over(env, obs, wrist, seed)


def _grasp_taking_over(env: PlayroomEnv, obs: dict, hand: Mover, seed: int) -> bool:
    """Run grasp_flat's solver from ``hand``'s mirror (a hand-over, as the play operator does)."""
    solver = make_solver("grasp_flat", rng=np.random.default_rng(seed))
    solver.reset(obs)
    solver.mover.take_over(hand)
    for _ in range(300):
        obs, _, terminated, truncated, info = env.step(solver.act(obs))
        if terminated or truncated or solver.done:
            break
    return bool(info["is_success"])


def test_grasp_succeeds_with_the_wrist_turned_far_the_other_way():
    outcomes = [r for r in (_grasp_after_turn(seed) for seed in range(40)) if r is not None][:6]
    assert len(outcomes) == 6
    assert sum(outcomes) >= 5, outcomes


def _grasp_with_offset(seed: int, offset: float, resync: bool) -> bool:
    """grasp_flat after a hand-over from a mover whose planning yaw is ``offset`` off its target's heading:
    what a turn held back by a contact leaves behind (see test_yaw_resync.py)."""
    env = PlayroomEnv(task="grasp_flat", max_episode_steps=500)
    obs, _ = env.reset(seed=seed)
    hand = Mover(np.random.default_rng(seed))
    hand.sync(scene_from_obs(obs).to_vector()[:8], reset=True)
    hand.yaw += offset
    if resync:
        hand.resync_yaw()
    return _grasp_taking_over(env, obs, hand, seed)


def test_a_grasp_after_a_yaw_offset_misses_unless_resynced():
    assert sum(_grasp_with_offset(seed, 0.6, resync=False) for seed in range(6)) <= 1
    assert sum(_grasp_with_offset(seed, 0.6, resync=True) for seed in range(6)) >= 5
