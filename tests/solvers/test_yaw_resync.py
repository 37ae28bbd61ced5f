"""The yaw that turns plan from follows the controller's orientation target (operator v5).

``Mover.yaw`` integrates the commanded turns, while the mirror of the controller's target is leashed to the
actual hand. When a contact holds the hand back (turning a block that resists) the two part, and every
later turn stopped that far from its goal: in 32 minutes of operator-v4 play the offset reached 0.6 rad, and
grasps in the shelf came down across the block's top and missed (53 pull_out_of_shelf attempts, 4 %
success). ``resync_yaw`` closes the gap and the operator calls it at the start of every behaviour; the
grasp it saves is tested in test_yaw_range.py.
"""

from __future__ import annotations

import math

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom.env import PlayroomEnv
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
