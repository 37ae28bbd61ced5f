"""The yaw that turns plan from follows the controller's orientation target (operator v5).

``Mover.yaw`` integrates the commanded turns, while the mirror of the controller's target is leashed to the
actual hand. When a contact holds the hand back (turning a block that resists) the two part, and every
later turn stopped that far from its goal: in 32 minutes of operator-v4 play the offset reached 0.6 rad, and
grasps in the shelf came down across the block's top and missed (53 pull_out_of_shelf attempts, 4 %
success). ``resync_yaw`` closes the gap and the operator calls it at the start of every behaviour.
"""

from __future__ import annotations

import math

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.solvers import make_solver, scene_from_obs
from lerobot_play.envs.playroom.solvers.motion import Mover, wrap_angle
from lerobot_play.operators.play_operator import PlayOperator


def _held_back_turn() -> Mover:
    """A mover that commands a 1 rad turn while the hand does not turn at all (held by a contact)."""
    mover = Mover()
    mover.sync(np.zeros(8), reset=True)
    for _ in range(60):
        mover.emit(np.zeros(3), d_yaw=1.0 / 60)
        mover.sync(np.zeros(8))  # the hand stays at yaw 0
    return mover


def test_a_held_back_turn_parts_yaw_from_the_target_and_resync_closes_the_gap():
    mover = _held_back_turn()
    # the controller leashes its target to within MAX_ROT_LEAD (0.35 rad) of the hand: the target stops there
    assert math.isclose(mover.target_heading(), 0.35, abs_tol=1e-6)
    assert math.isclose(mover.yaw, 1.0, abs_tol=1e-6)
    target, rot_target = mover.target.copy(), mover.rot_target.copy()
    off = mover.resync_yaw()
    assert math.isclose(off, 0.65, abs_tol=1e-6)
    assert math.isclose(mover.yaw, mover.target_heading(), abs_tol=1e-12)
    np.testing.assert_array_equal(mover.target, target)  # no controller target moves
    np.testing.assert_array_equal(mover.rot_target, rot_target)
    assert mover.resync_yaw() == 0.0


def _grasp_with_offset(seed: int, offset: float, resync: bool) -> bool:
    """grasp_flat by a solver taking over from a mover whose yaw is ``offset`` off its target's heading."""
    env = PlayroomEnv(task="grasp_flat", max_episode_steps=500)
    obs, _ = env.reset(seed=seed)
    hand = Mover(np.random.default_rng(seed))
    hand.sync(scene_from_obs(obs).to_vector()[:8], reset=True)
    hand.yaw = wrap_angle(hand.yaw + offset)  # what a held-back turn leaves behind
    if resync:
        hand.resync_yaw()
    solver = make_solver("grasp_flat", rng=np.random.default_rng(seed))
    solver.reset(obs)
    solver.mover.take_over(hand)
    for _ in range(300):
        obs, _, terminated, truncated, info = env.step(solver.act(obs))
        if terminated or truncated or solver.done:
            break
    return bool(info["is_success"])


def test_a_grasp_after_a_yaw_offset_misses_unless_resynced():
    seeds = range(6)
    missed = [_grasp_with_offset(seed, 0.6, resync=False) for seed in seeds]
    resynced = [_grasp_with_offset(seed, 0.6, resync=True) for seed in seeds]
    assert sum(missed) <= 2, missed
    assert sum(resynced) >= 5, resynced


def test_the_operator_starts_every_behaviour_from_its_target_heading():
    env = PlayroomEnv(max_episode_steps=10**6)
    obs, _ = env.reset(seed=3)
    op = PlayOperator(seed=3)
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    starts = 0
    for _ in range(1500):
        action = op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
        mover = op.ctx.mover
        if op.new_behaviour:
            starts += 1
            # resynced before the behaviour's first action (which turns by at most one step's yaw rate)
            assert abs(wrap_angle(mover.yaw - mover.target_heading())) < 0.1
            mover.yaw = wrap_angle(mover.yaw + 0.6)  # plant an offset for the next start to remove
        obs, *_ = env.step(action)
    assert starts > 5
