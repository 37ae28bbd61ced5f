"""The scripted play operator: reproducible, bounded, smooth; its task attempts (the canonical solvers with
tremor and per-attempt parameters) achieve their tasks, and its stand-up makes an upright block."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.datasets.human_play import make_play_env
from lerobot_play.envs.playroom import layout, scenes
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.solvers import make_solver
from lerobot_play.envs.playroom.solvers.common import holding
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.tasks import TASK_NAMES, achieved_tasks
from lerobot_play.operators import skills
from lerobot_play.operators.attempts import attempt
from lerobot_play.operators.play_operator import PlayOperator


def _roll(seed: int, steps: int, on_behaviour_end=None) -> np.ndarray:
    env = make_play_env()
    obs, _ = env.reset(seed=seed)
    op = PlayOperator(seed=seed, on_behaviour_end=on_behaviour_end)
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


def test_behaviour_end_callback_sees_every_behaviour_and_changes_nothing():
    ends = []
    np.testing.assert_array_equal(_roll(5, 900, on_behaviour_end=ends.append), _roll(5, 900))
    assert len(ends) >= 2 and sum(e.steps for e in ends) <= 900
    for end in ends:
        assert end.name and end.steps >= 1 and end.budget >= 1 and end.achieved <= set(TASK_NAMES)
        assert isinstance(end.scene, SceneState) and end.at_budget == (end.steps > end.budget)


def test_motion_is_smooth_not_bang_bang():
    a = _roll(7, 240)[:, :3]
    jerk = np.abs(np.diff(a, axis=0)).mean()
    span = float(F.ACTION_HIGH[0] - F.ACTION_LOW[0])
    assert jerk < 0.05 * span  # consecutive position deltas change by < 5 % of the range on average
    assert np.abs(a).max() > 0.1 * F.ACTION_HIGH[0]  # ... yet it does move


def _run(env, op, behaviour, start, task: str | None = None) -> bool:
    """Step ``behaviour`` in ``env`` as the operator would; whether ``task`` was achieved on the way."""
    ok = False
    for a in behaviour:
        obs, *_ = env.step(a)
        op.ctx.scene = SceneState.from_observation(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
        op.ctx.mover.sync(obs[F.ENV_KEY_STATE])
        ok = ok or (task is not None and task in achieved_tasks(start, op.ctx.scene))
    return ok


def _operator_at(env, seed: int) -> PlayOperator:
    obs, _ = env.reset(seed=seed)
    op = PlayOperator(seed=seed)
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    return op


@pytest.mark.parametrize("task", ["push_blue", "open_drawer", "grasp_flat", "knock"])
def test_a_task_attempt_achieves_its_task_from_the_task_start(task):
    env = PlayroomEnv(task=task, max_episode_steps=10**6, terminate_on_success=False)
    hits = 0
    for seed in (0, 1):
        op = _operator_at(env, seed)
        hits += _run(env, op, attempt(task)(op.ctx), env.start_state, task)
    assert hits >= 1  # attempts vary (and may fail, like a person's); at least one of two succeeds


def test_attempt_mirrors_the_solver_exactly():
    env = PlayroomEnv(task="open_sliding", max_episode_steps=10**6, terminate_on_success=False)
    op = _operator_at(env, 3)
    behaviour = attempt("open_sliding")(op.ctx)
    _run(env, op, (next(behaviour) for _ in range(40)), env.start_state)
    np.testing.assert_allclose(op.ctx.mover.target, env.controller.target_pos, atol=1e-5)
    np.testing.assert_allclose(op.ctx.mover.finger_target, env.controller.finger_target, atol=1e-5)


def test_execution_noise_sync_keeps_every_mirror_on_the_controllers_target():
    """Perturbed executed actions (DART): after ``sync_position_target`` the operator's mirror and the running
    solver's track the controller's true target, so the next clean step mirrors it exactly again; without
    the sync they lag the controller by the accumulated noise."""
    gaps = {}
    for sync in (True, False):
        env = PlayroomEnv(task="open_sliding", max_episode_steps=10**6, terminate_on_success=False)
        op = _operator_at(env, 3)
        behaviour = attempt("open_sliding")(op.ctx)
        rng = np.random.default_rng(0)
        for _ in range(30):
            executed = next(behaviour).copy()
            executed[:3] += rng.normal(0.0, 0.004, 3)
            obs, *_ = env.step(executed)
            op.ctx.scene = SceneState.from_observation(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
            op.ctx.mover.sync(obs[F.ENV_KEY_STATE])
            if sync:
                op.sync_position_target(env.controller.target_pos)
        assert len(op.ctx.followers) == 1  # the attempt's solver mirrors the same controller
        _run(env, op, (next(behaviour) for _ in range(1)), env.start_state)  # one clean step
        gaps[sync] = max(
            np.abs(m.target - env.controller.target_pos).max() for m in (op.ctx.mover, *op.ctx.followers)
        )
    assert gaps[True] < 1e-5 and gaps[False] > 1e-3


def test_sync_position_target_rejects_a_bad_target():
    op = PlayOperator(seed=0)
    with pytest.raises(ValueError, match="target: expected 3 finite values"):
        op.sync_position_target(np.array([0.3, np.nan, 0.1]))


def test_stand_up_puts_a_held_block_upright_on_the_desk():
    env = PlayroomEnv(task="grasp_flat", max_episode_steps=10**6, terminate_on_success=False)
    upright = 0
    for seed in (11, 12):  # seeds whose grasp and stand-up both work (stand-up succeeds ~50 %)
        op = _operator_at(env, seed)
        _run(env, op, attempt("grasp_flat")(op.ctx), env.start_state)
        assert holding(op.ctx.scene)
        _run(env, op, skills.stand_up(op.ctx), env.start_state)
        upright += op.ctx.scene.block_long_axis_up() > 0.94 and not holding(op.ctx.scene)
    assert upright == 2


@pytest.mark.parametrize("abandon", [False, True])
def test_an_attempt_that_runs_out_of_time_is_a_failure_not_a_partial_attempt(abandon):
    """Only an attempt stopped part way on purpose counts as abandoned (and may be retried at once); one that
    runs for the full MAX_BEHAVIOUR_S without finishing is a failure, discounted like any other."""
    from lerobot_play.operators import play_operator as po

    def hopeless(ctx):
        while True:
            yield ctx.mover.idle()

    env = make_play_env()
    obs, _ = env.reset(seed=0)
    op = PlayOperator(seed=0)
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    op._options = lambda: [po._Option("push_red", hopeless, 1.0)]
    op._start(op._choose())
    if abandon:  # as _start does with ABANDON_PROB
        op._abandoning, op._budget = True, 30
    assert op._budget == (30 if abandon else int(po.MAX_BEHAVIOUR_S * F.FPS))
    finished = []
    finish = op._finish
    op._finish = lambda abandoned: (finished.append(abandoned), finish(abandoned))
    for _ in range(op._budget + 1):
        op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    assert finished == [abandon]
    assert op._fails["push_red"] == 1  # neither is a success


def test_fingers_shut_on_a_block_still_in_the_drawer_is_not_holding_it():
    """A failed grasp_lift can leave the fingers closed around a block that stayed in the drawer; v3 took
    that for holding it and chose stand-ups and placements that could never work (operator v4)."""
    env = make_play_env()
    obs, _ = env.reset(seed=0)
    op = PlayOperator(seed=0)
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    scene = op.ctx.scene
    stuck = dataclasses.replace(
        scene,
        block_pos=np.array([0.31, -0.46, -0.09]),
        ee_pos=np.array([0.31, -0.46, -0.05]),
        fingers=np.array([0.025, 0.025]),
        drawer=0.12,
    )
    assert holding(stuck)
    op.ctx.scene = stuck
    names = {o.name for o in op._options() if o.weight > 0}
    assert not names & {"stand_up", "place_on_desk", "put_into_shelf", "wave_block"}
    assert "grasp_lift" in names or "push_red" in names
    lifted = dataclasses.replace(
        stuck, block_pos=np.array([0.31, -0.3, 0.2]), ee_pos=np.array([0.31, -0.3, 0.2])
    )
    op.ctx.scene = lifted
    assert "stand_up" in {o.name for o in op._options() if o.weight > 0}


@pytest.mark.parametrize(("pitch", "offered"), [(0.0, True), (math.pi / 2, True), (0.6, False)])
def test_grasp_lift_is_offered_for_a_lying_or_standing_block_in_the_open_drawer(pitch, offered):
    """A block standing in the drawer jams it part-closed; v4 offered grasp_lift only for a lying one, and
    the drawer tasks became a sink of failed attempts (operator v5). A leaning block is left alone."""
    env = make_play_env()
    obs, _ = env.reset(seed=0)
    op = PlayOperator(seed=0)
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    op.ctx.scene = dataclasses.replace(
        op.ctx.scene,
        block_pos=np.array([0.26, -0.46, -0.065]),
        block_euler=np.array([0.0, pitch, 0.0]),
        drawer=0.147,
    )
    weights = {o.name: o.weight for o in op._options()}
    assert (weights["grasp_lift"] > 0) == offered


def test_the_grasp_lift_solver_takes_a_standing_block_out_of_the_drawer():
    lifted = 0
    for seed in range(3):
        env = PlayroomEnv(task="grasp_lift", max_episode_steps=400)
        obs, _ = env.reset(seed=seed)
        env.physics.set_fixtures(env.physics.door_position(), 0.147)
        standing = np.zeros(4)  # a heading, then -90 degrees about y: the long axis (local x) points up
        mujoco.mju_mulQuat(
            standing, scenes.yaw_quat(0.3 * seed), np.array([math.sqrt(0.5), 0, -math.sqrt(0.5), 0])
        )
        env.physics.set_block_pose(
            [0.26, -0.456, layout.DRAWER_FLOOR_Z + layout.BLOCK_HALF_SIZE[0] + 0.002], standing
        )
        scenes.finish(env.physics)
        env._start = env.physics.snapshot()
        obs = env._observe()
        assert (
            SceneState.from_observation(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE]).block_long_axis_up()
            > 0.9
        )
        solver = make_solver("grasp_lift", rng=np.random.default_rng(seed))
        solver.reset(obs)
        for _ in range(400):
            obs, _, terminated, truncated, info = env.step(solver.act(obs))
            if terminated or truncated or solver.done:
                break
        lifted += bool(info["is_success"])
    assert lifted >= 2


def _option(name: str):
    from lerobot_play.operators import play_operator as po

    if name in po.TASK_NAMES:
        return po._task(name, 1.0)
    return po._Option(name, lambda ctx: iter(()), 1.0, is_task=False)


def test_curiosity_favours_rarely_seen_tasks_within_its_bounds():
    """v6: a task's choice weight is scaled by ((1 + mean count) / (1 + its count)) ** 2, clipped to
    CURIOSITY_RANGE; 1 while nothing has been seen, 1 for free play, and a set-up move gets the factor of what
    it enables."""
    from collections import Counter

    from lerobot_play.operators import play_operator as po

    op = PlayOperator(seed=0)
    assert all(op.curiosity(_option(n)) == 1.0 for n in ("push_red", "knock", "stand_up", "hover"))
    op.seen = Counter(dict.fromkeys(po.TASK_NAMES, 10))
    assert op.curiosity(_option("knock")) == pytest.approx(1.0)  # every task seen equally often
    op.seen.update(push_red=8, push_blue=14, knock=-4)  # 18, 24, 6; mean = (180 + 18) / 18 = 11
    assert op.curiosity(_option("knock")) == pytest.approx((12 / 7) ** 2)
    assert op.curiosity(_option("push_red")) == pytest.approx((12 / 19) ** 2)
    assert op.curiosity(_option("push_green")) == pytest.approx((12 / 11) ** 2)
    assert op.curiosity(_option("stand_up")) == pytest.approx((12 / 7) ** 2)  # it sets knock up
    assert op.curiosity(_option("hover")) == 1.0
    lo, hi = po.CURIOSITY_RANGE
    assert op.curiosity(_option("push_blue")) == lo  # (12 / 25) ** 2 = 0.23
    op.seen.update(push_red=400)
    assert op.curiosity(_option("knock")) == hi


def test_the_operator_counts_the_tasks_it_sees_and_turns_to_others():
    """It counts a button it pressed; after many red presses it picks push_red far less often than the
    other two buttons at the same base weight."""
    from collections import Counter

    from lerobot_play.operators import play_operator as po

    env = make_play_env()
    op = _operator_at(env, 0)
    op._options = lambda: [po._task(n, 1.0) for n in ("push_red", "push_green", "push_blue")]
    obs, _ = env.reset(seed=0)
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    for _ in range(int(2 * po.MAX_BEHAVIOUR_S * F.FPS)):
        obs, *_ = env.step(op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE]))
        if op.seen:
            break
    assert sum(op.seen.values()) == 1 and next(iter(op.seen)) in ("push_red", "push_green", "push_blue")
    op.seen = Counter(push_red=30, push_green=2, push_blue=2)
    picks = Counter(op._choose().name for _ in range(300))
    assert picks["push_red"] < 0.5 * min(picks["push_green"], picks["push_blue"])
