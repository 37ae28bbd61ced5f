"""Every task's scripted solver achieves its predicate from fresh seeded starts, through the action interface."""

from __future__ import annotations

import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.solvers import SOLVERS, make_solver
from lerobot_play.envs.playroom.solvers.buttons import PushButtonParams
from lerobot_play.envs.playroom.tasks import TASK_NAMES

N_STARTS = 20
MIN_SUCCESSES = 18
EPISODE_STEPS = 240
TEST_SEEDS = range(N_STARTS)  # disjoint from the shipped suite's seeds (>= 100000)


def test_registry_covers_every_task():
    assert sorted(SOLVERS) == sorted(TASK_NAMES)
    for name, cls in SOLVERS.items():
        assert cls.task == name


@pytest.mark.parametrize("task", TASK_NAMES, ids=TASK_NAMES)
def test_solver_succeeds_from_fresh_starts(task):
    env = PlayroomEnv(task=task, max_episode_steps=EPISODE_STEPS)
    successes = failures = 0
    for seed in TEST_SEEDS:
        if successes >= MIN_SUCCESSES or failures > N_STARTS - MIN_SUCCESSES:
            break  # the outcome is decided
        obs, _ = env.reset(seed=seed)
        solver = make_solver(task, rng=np.random.default_rng(seed))
        solver.reset(obs)
        for _ in range(EPISODE_STEPS):
            action = solver.act(obs)
            assert action.shape == (F.ACTION_DIM,) and action.dtype == np.float32
            assert np.all(action >= F.ACTION_LOW) and np.all(action <= F.ACTION_HIGH)
            obs, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                break
        assert not info["physics_unstable"], info["unstable_reason"]
        successes += bool(info["is_success"])
        failures += not info["is_success"]
    assert successes >= MIN_SUCCESSES, f"{task}: {successes}/{N_STARTS} successes"


def test_same_seed_same_actions():
    env = PlayroomEnv(task="grasp_flat")
    runs = []
    for _ in range(2):
        obs, _ = env.reset(seed=3)
        solver = make_solver("grasp_flat", rng=np.random.default_rng(3))
        solver.reset(obs)
        actions = []
        for _ in range(40):
            actions.append(solver.act(obs))
            obs, *_ = env.step(actions[-1])
        runs.append(np.stack(actions))
    np.testing.assert_array_equal(runs[0], runs[1])


def test_default_and_overridden_params():
    default = make_solver("push_red")
    assert default.params == PushButtonParams()
    custom = make_solver("push_red", rng=np.random.default_rng(0), depth=0.012)
    assert custom.params.depth == 0.012 and custom.params != default.params


@pytest.mark.parametrize(
    ("task", "params", "match"),
    [
        ("fly", {}, "task: no solver for 'fly'"),
        ("push_red", {"colour": 1}, r"params: unknown \['colour'\]"),
        ("push_red", {"depth": 0.001}, "depth: expected"),
        ("open_drawer", {"speed": 2.0}, "speed: expected"),
        ("rotate_left", {"turn": 3.0}, "turn: expected"),
        ("knock", {"angle": 3.0}, "angle: expected"),
    ],
)
def test_bad_input_is_named(task, params, match):
    with pytest.raises(ValueError, match=match):
        make_solver(task, **params)


def test_act_before_reset_and_bad_obs():
    solver = make_solver("push_blue")
    with pytest.raises(RuntimeError, match="call reset"):
        solver.act({"agent_pos": np.zeros(8), "environment_state": np.zeros(11)})
    with pytest.raises(ValueError, match="missing keys"):
        solver.reset({"agent_pos": np.zeros(8)})
