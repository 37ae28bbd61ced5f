"""Both recorders reset a stuck scene (:mod:`lerobot_play.datasets.stuck_scene`): the block left in the drawer
too long (``DRAWER_STUCK_S``), or still too long (``STUCK_S``)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.datasets import human_play, stuck_scene
from lerobot_play.datasets.human_play import make_play_env, record_play
from lerobot_play.datasets.writer import PlayDatasetWriter
from lerobot_play.envs.playroom import scenes
from lerobot_play.envs.playroom.tasks import block_in_drawer
from lerobot_play.robots.config_playroom_sim import PlayroomSimConfig
from lerobot_play.robots.playroom_sim import PlayroomSim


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
    monkeypatch.setattr(stuck_scene, "DRAWER_STUCK_S", 2.0)  # 60 frames
    monkeypatch.setattr(stuck_scene, "STUCK_S", 1e6)  # only the drawer rule can reset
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


def _drive_sim(stuck_reset: bool, steps: int) -> PlayroomSim:
    robot = PlayroomSim(PlayroomSimConfig(seed=0, stuck_reset=stuck_reset))
    robot.connect()
    try:
        idle = dict.fromkeys(F.ACTION_NAMES, 0.0)
        for _ in range(steps):
            robot.send_action(idle)
    finally:
        robot.disconnect()
    return robot


@pytest.mark.parametrize(("in_drawer", "stuck_reset"), [(True, True), (True, False), (False, True)])
def test_the_sim_robot_resets_a_scene_with_the_block_left_in_the_drawer(monkeypatch, in_drawer, stuck_reset):
    monkeypatch.setattr(stuck_scene, "DRAWER_STUCK_S", 1.0)  # 30 frames
    monkeypatch.setattr(stuck_scene, "STUCK_S", 1e6)
    if in_drawer:
        monkeypatch.setattr(human_play, "make_play_env", lambda *a: _BlockInDrawer(make_play_env(*a)))
    robot = _drive_sim(stuck_reset, 100)
    # connect() resets once; then, block in the drawer, one reset after every 31 frames (at 31, 62, 93)
    assert robot.reset_count == (4 if in_drawer and stuck_reset else 1)


@pytest.mark.parametrize("stuck_reset", [True, False])
def test_the_sim_robot_resets_a_scene_whose_block_lies_still(monkeypatch, stuck_reset):
    monkeypatch.setattr(stuck_scene, "STUCK_S", 1.0)  # 30 frames; an idle arm leaves the block still
    robot = _drive_sim(stuck_reset, 100)
    assert robot.reset_count == (4 if stuck_reset else 1)


def test_the_watch_counts_still_and_drawer_frames_and_restarts():
    state = np.zeros(F.ENV_DIM, dtype=np.float32)
    state[:3] = (0.3, 0.0, 0.025)  # on the desk
    watch = stuck_scene.StuckWatch(state)
    for _ in range(5):
        watch.update(state)
    assert (watch.still_frames, watch.drawer_frames, watch.stuck()) == (5, 0, "")
    moved = state.copy()
    moved[0] += 2 * stuck_scene.STUCK_DIST
    watch.update(moved)
    assert watch.still_frames == 0
    for _ in range(int(stuck_scene.STUCK_S * F.FPS) + 1):
        watch.update(moved)
    assert "has not moved for 45 s" in watch.stuck()
    watch.restart(state)
    assert (watch.still_frames, watch.drawer_frames, watch.stuck()) == (0, 0, "")
