"""The recorder resets the scene when the block has lain in the drawer too long (``DRAWER_STUCK_S``)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.datasets import human_play
from lerobot_play.datasets.human_play import make_play_env, record_play
from lerobot_play.datasets.writer import PlayDatasetWriter
from lerobot_play.envs.playroom import scenes
from lerobot_play.envs.playroom.tasks import block_in_drawer


class _Idle:
    """An operator that keeps every target where it is; each step may end an episode."""

    new_behaviour = True

    def reset(self, agent_pos, environment_state) -> None:
        pass

    def act(self, agent_pos, environment_state) -> np.ndarray:
        return np.zeros(F.ACTION_DIM, dtype=np.float32)


class _BlockInDrawer(gym.Wrapper):
    """Every reset lays the block in the open drawer."""

    def reset(self, **kwargs):
        _, info = self.env.reset(**kwargs)
        env = self.env.unwrapped
        scenes.place_block_in_drawer(np.random.default_rng(0), env.physics)
        env.physics.forward()
        return env._observe(), info


@pytest.mark.parametrize("in_drawer", [True, False])
def test_a_block_left_in_the_drawer_gets_the_scene_reset(tmp_path, monkeypatch, in_drawer):
    monkeypatch.setattr(human_play, "DRAWER_STUCK_S", 2.0)  # 60 frames
    monkeypatch.setattr(human_play, "STUCK_S", 1e6)  # only the drawer rule can reset
    env = make_play_env()
    env = _BlockInDrawer(env) if in_drawer else env
    with PlayDatasetWriter(tmp_path / "ds", producer="test") as writer:
        stats = record_play(writer, 300, 30, seed=0, env=env, operator_factory=lambda s: _Idle())
    state = env.unwrapped.physics.observation_vector()[F.STATE_DIM :]
    drawer = float(state[F.ENV_NAMES.index("drawer")])
    assert block_in_drawer(*state[:3].tolist(), drawer) is in_drawer
    assert stats.frames == 300
    # in the drawer: reset at the end of every third 30-frame episode (90 > 60 frames there)
    assert stats.resets == (3 if in_drawer else 0)
