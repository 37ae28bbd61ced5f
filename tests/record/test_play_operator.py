"""The scripted play operator: reproducible, bounded, smooth, and its skills achieve their tasks."""

from __future__ import annotations

import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.datasets.human_play import make_play_env
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.tasks import achieved_tasks
from lerobot_play.operators import skills
from lerobot_play.operators.play_operator import PlayOperator


def _roll(seed: int, steps: int) -> np.ndarray:
    env = make_play_env()
    obs, _ = env.reset(seed=seed)
    op = PlayOperator(seed=seed)
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    actions = []
    for _ in range(steps):
        a = op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
        actions.append(a)
        obs, *_ = env.step(a)
    return np.array(actions)


def test_same_seed_same_actions_and_within_bounds():
    a, b, c = _roll(5, 240), _roll(5, 240), _roll(6, 240)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert a.dtype == np.float32 and a.shape == (240, F.ACTION_DIM)
    assert (a >= F.ACTION_LOW).all() and (a <= F.ACTION_HIGH).all()


def test_motion_is_smooth_not_bang_bang():
    a = _roll(7, 240)[:, :3]
    jerk = np.abs(np.diff(a, axis=0)).mean()
    span = float(F.ACTION_HIGH[0] - F.ACTION_LOW[0])
    assert jerk < 0.05 * span  # consecutive position deltas change by < 5 % of the range on average
    assert np.abs(a).max() > 0.1 * F.ACTION_HIGH[0]  # ... yet it does move


@pytest.mark.parametrize(
    ("task", "skill"),
    [
        ("push_blue", lambda c: skills.push_button(c, 2)),
        ("open_drawer", skills.open_drawer),
        ("grasp_flat", skills.grasp),
    ],
)
def test_a_skill_achieves_its_task_from_the_task_start(task, skill):
    env = PlayroomEnv(task=task, max_episode_steps=10**6, terminate_on_success=False)
    hits = 0
    for seed in (0, 1):
        obs, _ = env.reset(seed=seed)
        op = PlayOperator(seed=seed)
        op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
        start, ok = env.start_state, False
        for a in skill(op.ctx):
            obs, *_ = env.step(a)
            op.ctx.scene = SceneState.from_observation(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
            op.ctx.hand.sync(obs[F.ENV_KEY_STATE])
            ok = ok or task in achieved_tasks(start, op.ctx.scene)
        hits += ok
    assert hits >= 1  # attempts vary (and may fail, like a person's); at least one of two succeeds
