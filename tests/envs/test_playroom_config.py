"""LeRobot integration: the ``playroom`` EnvConfig, stock make_env, the gym id, suites, the CLI."""

from __future__ import annotations

import importlib.machinery
import subprocess
import sys
import types
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from lerobot.envs.configs import EnvConfig
from lerobot.envs.factory import make_env, make_env_config
from lerobot.envs.utils import env_to_policy_features

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom import config as cfg_module
from lerobot_play.envs.playroom.config import PlayroomEnvConfig, parse_tasks
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.state import block_rotation_feature
from lerobot_play.envs.playroom.tasks import TASK_NAMES


def test_registered_with_lerobot_and_gymnasium():
    assert "playroom" in EnvConfig.get_known_choices()
    assert isinstance(make_env_config("playroom"), PlayroomEnvConfig)
    env = gym.make("lerobot_play/Playroom-v0", task="push_red", obs_type="state")
    obs, _ = env.reset(seed=0)
    assert obs["agent_pos"].shape == (F.STATE_DIM,)
    assert env.unwrapped.task == "push_red"


def test_stock_make_env_builds_the_18_task_suite():
    envs = make_env(PlayroomEnvConfig(task="all"), n_envs=1)
    assert list(envs) == list(TASK_NAMES) and all(list(ids) == [0] for ids in envs.values())
    vec = envs["open_sliding"][0]
    assert isinstance(vec, gym.vector.VectorEnv)
    assert vec.call("task")[0] == "open_sliding"
    assert vec.call("_max_episode_steps") == (240,)
    obs, info = vec.reset(seed=0)
    assert obs[F.OBS_ENV_STATE].shape == (1, F.ENV_DIM)
    assert obs[F.OBS_BLOCK_ROTATION].shape == (1, F.BLOCK_ROTATION_DIM)  # as the play datasets store it
    np.testing.assert_array_equal(
        obs[F.OBS_BLOCK_ROTATION][0], block_rotation_feature(obs[F.OBS_ENV_STATE][0])
    )
    _, _, _, _, info = vec.step(np.zeros((1, 8), np.float32))
    assert info["is_success"].shape == (1,)
    assert vec.descriptor.robot_type == "playroom" and vec.descriptor.control_mode == "delta"
    for suite in envs.values():
        suite[0].close()


def test_the_overview_map_is_optional_and_changes_no_other_observation():
    from lerobot_play.envs.playroom import overview
    from lerobot_play.envs.playroom.integration import OVERVIEW_KEY

    runs = {}
    for flag in (True, False):
        vec = make_env(PlayroomEnvConfig(task="open_drawer", overview=flag), n_envs=2)["open_drawer"][0]
        assert (OVERVIEW_KEY in vec.descriptor.observation_space().spaces) is flag
        obs, _ = vec.reset(seed=3)
        frames = [obs]
        for step in range(5):
            action = np.full((2, F.ACTION_DIM), 0.2 * (-1) ** step, np.float32)
            frames.append(vec.step(action)[0])
        vec.close()
        runs[flag] = frames
    for with_map, without in zip(runs[True], runs[False], strict=True):
        image = with_map.pop(OVERVIEW_KEY)
        assert image.shape == (2, overview.HEIGHT, overview.WIDTH, 3) and image.dtype == np.uint8
        state = np.concatenate([with_map[F.OBS_STATE][1], with_map[F.OBS_ENV_STATE][1]])
        np.testing.assert_array_equal(image[1], overview.draw(state, with_map[F.OBS_GOAL][1]))
        assert sorted(with_map) == sorted(without)
        for key, value in with_map.items():
            np.testing.assert_array_equal(value, without[key])


def test_the_overview_needs_the_environment_state():
    with pytest.raises(ValueError, match="overview.*pixels_agent_pos"):
        PlayroomEnv(obs_type="pixels_agent_pos", overview=True)


def test_the_integration_describes_the_env_without_building_it():
    from lerobot.sim.integrations import playroom

    settings = playroom.sim_settings(
        "push_red", env_kwargs={"obs_type": "pixels_state", "include_goal": True}
    )
    assert settings["features"] == {
        F.ACTION: (F.ACTION_DIM,),
        F.OBS_STATE: (F.STATE_DIM,),
        F.OBS_ENV_STATE: (F.ENV_DIM,),
        F.OBS_BLOCK_ROTATION: (F.BLOCK_ROTATION_DIM,),
        F.OBS_GOAL: (F.FULL_STATE_DIM,),
        F.OBS_IMAGES_PREFIX + "side": (128, 128, 3),
    }
    assert settings["state_names"] == list(F.STATE_NAMES) and settings["action_names"] == list(F.ACTION_NAMES)


def test_config_choices_mirror_the_env():
    from lerobot_play.envs.playroom import env as env_module

    assert cfg_module.OBS_TYPES == env_module.OBS_TYPES
    assert cfg_module.RESET_MODES == env_module.RESET_MODES


def test_task_selection_keeps_tasks_order_and_rejects_unknown_names():
    assert parse_tasks("sweep_right,grasp_lift") == ["grasp_lift", "sweep_right"]
    assert parse_tasks("all") == list(TASK_NAMES)
    config = PlayroomEnvConfig(task="push_blue,open_drawer", suite="none")
    assert config.task == "open_drawer,push_blue"  # make_env reads suites from the comma list
    envs = make_env(config, n_envs=2)
    assert list(envs) == ["open_drawer", "push_blue"]
    assert envs["push_blue"][0].num_envs == 2
    with pytest.raises(ValueError, match="unknown task.*fly"):
        PlayroomEnvConfig(task="push_red,fly")
    with pytest.raises(ValueError, match="env.obs_type"):
        PlayroomEnvConfig(obs_type="depth")


def test_features_map_to_lerobot_keys():
    features = env_to_policy_features(
        PlayroomEnvConfig(obs_type="pixels_state", cameras=("side",), suite="none")
    )
    assert features[F.OBS_STATE].shape == (F.STATE_DIM,)
    assert features[F.OBS_ENV_STATE].shape == (F.ENV_DIM,)
    assert features[F.OBS_IMAGES_PREFIX + "side"].shape == (3, 128, 128)
    assert features[F.ACTION].shape == (F.ACTION_DIM,)
    assert F.OBS_GOAL not in features
    with pytest.raises(ValueError, match="env.include_goal"):
        PlayroomEnvConfig(suite="none", include_goal=True)


def test_instances_come_from_the_suite_module_when_it_exists(monkeypatch):
    maker = PlayroomEnv(task="push_red")
    maker.reset(seed=7)
    inst = maker.make_instance(goal=np.full(19, 0.01))
    suite = types.ModuleType(cfg_module.SUITE_MODULE)
    suite.__spec__ = importlib.machinery.ModuleSpec(cfg_module.SUITE_MODULE, None)
    suite.load_suite = lambda: {"push_red": [inst]}
    monkeypatch.setitem(sys.modules, cfg_module.SUITE_MODULE, suite)
    config = PlayroomEnvConfig(task="push_red")
    assert config.include_goal and F.ENV_KEY_GOAL in config.features
    assert env_to_policy_features(config)[F.OBS_GOAL].shape == (F.FULL_STATE_DIM,)
    vec = make_env(config, n_envs=1)["push_red"][0]
    obs, _ = vec.reset(seed=0)
    np.testing.assert_allclose(obs[F.OBS_GOAL][0], 0.01)
    np.testing.assert_allclose(obs[F.OBS_ENV_STATE][0], maker.start_state.to_vector()[8:], atol=1e-6)


def test_a_missing_suite_is_one_clear_error(monkeypatch, tmp_path):
    suite = types.ModuleType(cfg_module.SUITE_MODULE)
    suite.__spec__ = importlib.machinery.ModuleSpec(cfg_module.SUITE_MODULE, None)

    def missing(version="v1"):
        raise FileNotFoundError(f"no suite {version!r}")

    suite.load_suite = missing
    monkeypatch.setitem(sys.modules, cfg_module.SUITE_MODULE, suite)
    with pytest.raises(ValueError, match="env.suite: the 'neutral' suite's files are missing: no suite 'v1'"):
        PlayroomEnvConfig(task="push_red")
    monkeypatch.undo()
    with pytest.raises(ValueError, match=r"env.suite_path: .*nowhere.npz does not exist"):
        PlayroomEnvConfig(task="push_red", suite_path=str(tmp_path / "nowhere.npz"))
    config = PlayroomEnvConfig(task="push_red", suite="none")
    assert not config.include_goal and F.ENV_KEY_GOAL not in config.features
    with pytest.raises(ValueError, match="env.suite: expected one of"):
        PlayroomEnvConfig(task="push_red", suite="auto")


def test_lerobot_eval_cli_knows_the_env():
    eval_bin = Path(sys.executable).parent / "lerobot-eval"
    out = subprocess.run(
        [str(eval_bin), "--env.type=playroom", "--help"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    assert "--env.task" in out.stdout and "--env.reset_mode" in out.stdout
