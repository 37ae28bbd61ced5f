"""PlayroomEnv contract: gymnasium checks, seeding, instances and reset modes, bad input, instability."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.env import PhysicsUnstableError, PlayroomEnv
from lerobot_play.envs.playroom.instances import TaskInstance
from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION


def _rollout(env: PlayroomEnv, seed: int, n: int = 30) -> np.ndarray:
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [np.r_[obs["agent_pos"], obs["environment_state"]]]
    for _ in range(n):
        obs, *_ = env.step(rng.uniform(F.ACTION_LOW, F.ACTION_HIGH).astype(np.float32))
        out.append(np.r_[obs["agent_pos"], obs["environment_state"]])
    return np.array(out)


@pytest.mark.parametrize("task", [None, "open_drawer"], ids=["free_play", "open_drawer"])
def test_gymnasium_check_env_state(task):
    env = PlayroomEnv(task=task)
    check_env(env, skip_render_check=False)
    assert env.metadata["render_fps"] == 30


def test_gymnasium_check_env_pixels():
    env = PlayroomEnv(
        task="push_red", obs_type="pixels_state", cameras=("side", "opposite"), image_size=(32, 48)
    )
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    assert obs["pixels"]["side"].shape == (32, 48, 3) and obs["pixels"]["side"].dtype == np.uint8
    assert obs["pixels"]["side"].std() > 5  # an actual picture, not a blank frame
    frame = env.render()
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    env.close()


def test_pixels_agent_pos_has_no_environment_state():
    env = PlayroomEnv(obs_type="pixels_agent_pos", image_size=(16, 16))
    obs, _ = env.reset(seed=0)
    assert set(obs) == {"agent_pos", "pixels"} and env.observation_space.contains(obs)
    env.close()


def test_same_seed_same_actions_is_bit_identical(play_env):
    a = _rollout(play_env, seed=3)
    b = _rollout(PlayroomEnv(), seed=3)
    np.testing.assert_array_equal(a, b)


def test_resets_are_randomised_across_seeds(play_env):
    starts = np.array([np.r_[play_env.reset(seed=s)[0]["environment_state"]] for s in range(6)])
    assert len({tuple(np.round(row, 6)) for row in starts}) == 6
    assert starts[:, 0].std() > 0.01  # block x varies


def test_observations_do_not_share_memory(play_env):
    obs0, _ = play_env.reset(seed=0)
    obs1, *_ = play_env.step(np.zeros(8, np.float32))
    for key in ("agent_pos", "environment_state"):
        assert not np.shares_memory(obs0[key], obs1[key])
    assert obs0["agent_pos"].dtype == np.float32


def test_info_and_task_attributes():
    env = PlayroomEnv(task="push_blue")
    _, info = env.reset(seed=0)
    assert info["is_success"] is False and info["physics_unstable"] is False
    assert env.task == "push_blue" and "blue" in env.task_description
    assert env._max_episode_steps == 240
    assert PlayroomEnv().task_description == "free play"


def test_truncation_at_max_episode_steps():
    env = PlayroomEnv(max_episode_steps=3)
    env.reset(seed=0)
    flags = [env.step(np.zeros(8))[3] for _ in range(3)]
    assert flags == [False, False, True]


@pytest.mark.parametrize(
    "action,match",
    [(np.zeros(7), "shape"), (np.zeros((1, 8)), "shape"), (np.r_[np.zeros(7), np.nan], "finite")],
    ids=["short", "batched", "nan"],
)
def test_bad_actions_raise(play_env, action, match):
    play_env.reset(seed=0)
    with pytest.raises(ValueError, match=f"action.*{match}"):
        play_env.step(action)


def test_out_of_bound_actions_are_clipped(play_env):
    play_env.reset(seed=0)
    target0 = play_env.controller.target_pos.copy()
    play_env.step(np.r_[10.0, 0, 0, 0, 0, 0, 0, 0])
    assert play_env.controller.target_pos[0] - target0[0] == pytest.approx(F.ACTION_HIGH[0])


@pytest.mark.parametrize(
    "kwargs,field",
    [
        ({"task": "fly"}, "task"),
        ({"obs_type": "depth"}, "obs_type"),
        ({"reset_mode": "random"}, "reset_mode"),
        ({"max_episode_steps": 0}, "max_episode_steps"),
        ({"render_mode": "human"}, "render_mode"),
        ({"cameras": ("wrist",)}, "cameras"),
        ({"image_size": (1000, 10)}, "image_size"),
        ({"include_goal": True}, None),
    ],
    ids=[
        "task",
        "obs_type",
        "reset_mode",
        "steps",
        "render_mode",
        "camera",
        "image_size",
        "goal_without_instance",
    ],
)
def test_bad_settings_raise_naming_the_field(kwargs, field):
    if field is None:  # a goal observation needs an instance at reset
        with pytest.raises(ValueError, match="instance"):
            PlayroomEnv(**kwargs).reset(seed=0)
        return
    with pytest.raises(ValueError, match=field):
        PlayroomEnv(**kwargs)


def test_unknown_reset_option_raises_but_host_markers_pass(play_env):
    with pytest.raises(ValueError, match="options"):
        play_env.reset(seed=0, options={"instanse": None})
    play_env.reset(seed=0, options={"lerobot_new_rollout": True})


def test_instance_restores_the_exact_start_and_exposes_the_goal():
    env = PlayroomEnv(task="push_green")
    env.reset(seed=5)
    env.physics.set_lights((True, False, True))
    goal = np.arange(19, dtype=np.float64) * 0.01
    inst = env.make_instance(goal=goal, meta={"seed": 5})
    ref = [env.step(np.full(8, 0.003))[0] for _ in range(10)]
    inst = TaskInstance.from_dict(inst.to_dict())  # survives JSON-style serialisation
    assert inst.predicate_version == PREDICATE_VERSION

    replay_env = PlayroomEnv(task="push_green", instances=[inst])
    obs, _ = replay_env.reset(seed=0)
    np.testing.assert_allclose(obs["goal"], goal.astype(np.float32))
    assert replay_env.physics.lights() == (True, False, True)
    for expected in ref:
        got = replay_env.step(np.full(8, 0.003))[0]
        np.testing.assert_array_equal(got["agent_pos"], expected["agent_pos"])
        np.testing.assert_array_equal(got["environment_state"], expected["environment_state"])


def test_free_play_env_can_replay_an_instance_then_return_to_free_play():
    maker = PlayroomEnv(task="knock")
    maker.reset(seed=1)
    inst = maker.make_instance()
    env = PlayroomEnv()
    env.reset(options={"instance": inst})
    # the block stands upright in a knock instance; toppling it by setting the state counts as success
    env.physics.set_block_pose(
        inst.goal[8:11] * [1, 1, 0] + [0, 0, layout.BLOCK_FLAT_Z + 0.001], [1, 0, 0, 0]
    )
    env.physics.forward()
    assert env.step(np.zeros(8))[4]["is_success"]
    env.reset(seed=0)
    assert not env.step(np.zeros(8))[4]["is_success"]  # free play again: no task, no success


def test_seeded_resets_walk_through_the_instances():
    maker = PlayroomEnv(task="open_drawer")
    insts = []
    for seed in range(3):
        maker.reset(seed=seed)
        insts.append(maker.make_instance(meta={"i": seed}))
    env = PlayroomEnv(task="open_drawer", instances=insts)
    picked = []
    for seed in range(10, 16):
        env.reset(seed=seed)
        picked.append(env.instance.meta["i"])
    assert picked == [1, 2, 0, 1, 2, 0]


def test_neutral_reset_mode_moves_only_the_arm():
    env = PlayroomEnv(task="open_drawer")
    env.reset(seed=2)
    inst = env.make_instance()
    obs, _ = env.reset(options={"instance": inst, "arm": "neutral"})
    np.testing.assert_allclose(obs["agent_pos"][:3], layout.HOME_EE_POS, atol=5e-3)
    np.testing.assert_allclose(obs["environment_state"], inst.goal[8:].astype(np.float32), atol=2e-3)


def test_instance_of_another_task_is_rejected():
    env = PlayroomEnv(task="push_red")
    env.reset(seed=0)
    inst = env.make_instance()
    with pytest.raises(ValueError, match="instance.task"):
        PlayroomEnv(task="push_blue").reset(options={"instance": inst})
    bad = TaskInstance(task="push_red", physics_state=np.zeros(5), goal=np.zeros(19), predicate_version="x")
    with pytest.raises(ValueError, match="physics_state"):
        PlayroomEnv(task="push_red").reset(options={"instance": bad})


def test_block_leaving_the_scene_is_reported_not_silent():
    env = PlayroomEnv()
    env.reset(seed=0)
    env.physics.set_block_pose([0.3, 0.0, -0.5], [1, 0, 0, 0])  # under the desk, not in the drawer
    _, _, terminated, _, info = env.step(np.zeros(8))
    assert info["physics_unstable"] and terminated and "block" in info["unstable_reason"]
    strict = PlayroomEnv(raise_on_unstable=True)
    strict.reset(seed=0)
    strict.physics.set_block_pose([3.0, 0.0, 0.5], [1, 0, 0, 0])
    with pytest.raises(PhysicsUnstableError, match="left the scene"):
        strict.step(np.zeros(8))


@pytest.mark.parametrize(
    "task,edit",
    [
        ("open_drawer", lambda p: p.set_fixtures(p.door_position(), 0.13)),
        ("close_sliding", lambda p: p.set_fixtures(0.0, p.drawer_position())),
    ],
    ids=["open_drawer", "close_sliding"],
)
def test_setting_the_goal_state_makes_the_task_succeed(task, edit):
    env = PlayroomEnv(task=task)
    env.reset(seed=4)
    edit(env.physics)
    env.physics.forward()
    _, reward, terminated, _, info = env.step(np.zeros(8))
    assert info["is_success"] and reward == 1.0 and terminated
