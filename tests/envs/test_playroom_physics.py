"""Physical behaviour: stability under random/zero actions, rest, buttons toggling lights, state save/restore."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from env_driving import drive_to

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.physics import PlayroomPhysics, _quat_to_block_euler
from lerobot_play.envs.playroom.state import _block_euler_from_rowmajor

RANDOM_EPISODES = 12  # x 240 steps of uniform random actions
ZERO_EPISODES = 4  # x 240 steps of zero actions
REST_TOLERANCE = 1e-3  # m: a resting block moves less than this under zero actions
PENETRATION_TOLERANCE = 0.004  # m: deepest contact penetration allowed


def _assert_sane(env: PlayroomEnv, info: dict, where: str) -> None:
    d = env.physics.data
    assert not info["physics_unstable"], f"{where}: {info['unstable_reason']}"
    assert d.warning.number.sum() == 0, f"{where}: MuJoCo warnings {d.warning.number}"
    assert np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all(), where
    block_z = env.physics.block_pose()[0][2]
    assert block_z > layout.DRAWER_FLOOR_Z, f"{where}: block sank to z={block_z:.3f}"
    if d.ncon:
        assert d.contact.dist[: d.ncon].min() > -PENETRATION_TOLERANCE, f"{where}: deep penetration"


def test_random_actions_stay_stable(play_env):
    rng = np.random.default_rng(0)
    for episode in range(RANDOM_EPISODES):
        play_env.reset(seed=100 + episode)
        for step in range(play_env._max_episode_steps):
            action = rng.uniform(F.ACTION_LOW, F.ACTION_HIGH).astype(np.float32)
            *_, info = play_env.step(action)
            _assert_sane(play_env, info, f"random episode {episode} step {step}")


def test_zero_actions_keep_the_scene_at_rest(play_env):
    for episode in range(ZERO_EPISODES):
        obs0, _ = play_env.reset(seed=200 + episode)
        for step in range(play_env._max_episode_steps):
            obs, *_, info = play_env.step(np.zeros(8, np.float32))
            _assert_sane(play_env, info, f"zero episode {episode} step {step}")
        moved = np.abs(obs["environment_state"] - obs0["environment_state"])
        assert moved[:3].max() < REST_TOLERANCE, f"block drifted by {moved[:3]} (episode {episode})"
        assert moved[6:].max() < REST_TOLERANCE, f"fixtures drifted by {moved[6:]} (episode {episode})"
        np.testing.assert_allclose(obs["agent_pos"][:3], obs0["agent_pos"][:3], atol=2e-3)


def test_pressing_a_button_toggles_its_light_once_per_press():
    env = PlayroomEnv(task="push_green", terminate_on_success=False)
    env.reset(seed=1)
    env.physics.set_lights((False, False, False))
    x, y = layout.BUTTON_XY[1]
    above, pressed = [x, y, layout.BUTTON_TOP_Z + 0.06], [x, y, layout.BUTTON_TOP_Z - 0.012]
    drive_to(env, above, fingers=(0.0, 0.0))
    infos = drive_to(env, pressed, steps=25)
    assert any(i["is_success"] for i in infos)
    assert env.physics.lights() == (False, True, False)  # held down: toggled once, not every step
    drive_to(env, above, steps=20)
    assert env.physics.button_displacements()[1] < layout.BUTTON_RELEASE_DEPTH  # the spring pushed it back
    drive_to(env, pressed, steps=25)
    assert env.physics.lights() == (False, False, False)  # second press toggles it off


def test_full_state_round_trip_includes_lights():
    physics = PlayroomPhysics()
    physics.reset_home()
    physics.set_lights((True, False, True))
    physics.set_fixtures(door=0.1, drawer=0.05)
    physics.forward()
    state = physics.get_state()
    vector = physics.observation_vector()
    physics.reset_home()
    assert physics.lights() == (False, False, False)
    physics.set_state(state)
    assert physics.lights() == (True, False, True)
    np.testing.assert_array_equal(physics.observation_vector(), vector)
    lit = physics.model.mat_rgba[physics.light_mats[0]]
    dark = physics.model.mat_rgba[physics.light_mats[1]]
    assert lit[:3].max() > dark[:3].max()
    with pytest.raises(ValueError, match="state"):
        physics.set_state(state[:-1])


def test_drawer_opens_when_pulled_by_the_handle():
    env = PlayroomEnv(task="open_drawer")
    env.reset(seed=2)
    hook = [
        layout.DRAWER_HANDLE_X,
        layout.DRAWER_HOOK_Y_CLOSED - env.start_state.drawer,
        layout.DRAWER_HANDLE_Z,
    ]
    drive_to(env, [hook[0], hook[1], 0.12], fingers=(0.0, 0.0))
    drive_to(env, hook)
    infos = drive_to(env, [hook[0], hook[1] - 0.15, hook[2]], steps=40)
    assert any(i["is_success"] for i in infos)
    assert env.physics.drawer_position() > 0.1


def test_hindsight_labels_from_float32_observations_match_live_success():
    """The design rule: success is computable from the stored 19-D observation alone."""
    from lerobot_play.envs.playroom.state import SceneState
    from lerobot_play.envs.playroom.tasks import achieved_tasks, get_task

    env = PlayroomEnv(task="open_drawer", terminate_on_success=False)
    obs0, _ = env.reset(seed=3)
    start = SceneState.from_observation(obs0["agent_pos"], obs0["environment_state"])
    hook = [
        layout.DRAWER_HANDLE_X,
        layout.DRAWER_HOOK_Y_CLOSED - env.start_state.drawer,
        layout.DRAWER_HANDLE_Z,
    ]
    live, relabelled = [], []
    for target, steps in (
        ([hook[0], hook[1], 0.12], 40),
        (hook, 40),
        ([hook[0], hook[1] - 0.15, hook[2]], 40),
    ):
        for _ in range(steps):
            action = np.zeros(8)
            action[:3] = np.clip(np.asarray(target) - env.controller.target_pos, -0.02, 0.02)
            action[6:] = -0.005  # closed fingers fit between the handle bar and the panel
            obs, _, _, _, info = env.step(action)
            now = SceneState.from_observation(obs["agent_pos"], obs["environment_state"])
            live.append(info["is_success"])
            relabelled.append(get_task("open_drawer").predicate(start, now))
            assert ("open_drawer" in achieved_tasks(start, now)) == relabelled[-1]
    assert any(live) and live == relabelled


def _full_matrix_block_euler(w: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """The block's angles through the whole row-major rotation matrix of (w, x, y, z)."""
    r = (
        1 - 2 * (y * y + z * z),
        2 * (x * y - w * z),
        2 * (x * z + w * y),
        2 * (x * y + w * z),
        1 - 2 * (x * x + z * z),
        2 * (y * z - w * x),
        2 * (x * z - w * y),
        2 * (y * z + w * x),
        1 - 2 * (x * x + y * y),
    )
    return _block_euler_from_rowmajor(r)


def test_block_angles_from_the_quaternion_match_the_full_matrix_bit_for_bit():
    """physics computes only the matrix entries the angles read; the same floats as the whole matrix, also
    at the upright block's gimbal lock (pitch = +-90 deg) and around it."""
    rng = np.random.default_rng(0)
    quats = [q / np.linalg.norm(q) for q in rng.standard_normal((20000, 4))]
    s = np.sqrt(0.5)
    for tilt in (0.0, 1e-12, 1e-9, 1e-6, 1e-4):  # upright about +-y, slightly off, turned about z
        for yaw in np.linspace(-np.pi, np.pi, 9):
            for sign in (1.0, -1.0):
                up = np.array([s, 0.0, sign * s, 0.0]) + tilt * rng.standard_normal(4)
                turn = np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])
                q = np.zeros(4)
                mujoco.mju_mulQuat(q, turn, up / np.linalg.norm(up))
                quats.append(q)
    locked = 0
    for q in quats:
        w, x, y, z = q.tolist()
        expected = _full_matrix_block_euler(w, x, y, z)
        assert _quat_to_block_euler([w, x, y, z]) == expected
        assert np.array([_quat_to_block_euler([w, x, y, z])]).tobytes() == np.array([expected]).tobytes()
        locked += expected[0] == 0.0 and abs(abs(expected[1]) - np.pi / 2) < 1e-4
    assert locked > 20  # the gimbal-lock branch was exercised
