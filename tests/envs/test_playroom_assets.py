"""The MJCF scene: compiles, is fully named, matches layout.py, and steps stably under random control."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.physics import SCENE_XML, PlayroomPhysics


@pytest.fixture(scope="module")
def physics():
    return PlayroomPhysics()


def test_every_joint_body_site_geom_and_actuator_is_named(physics):
    m = physics.model
    for kind, count in (("joint", m.njnt), ("site", m.nsite), ("geom", m.ngeom), ("actuator", m.nu)):
        names = [
            mujoco.mj_id2name(m, getattr(mujoco.mjtObj, f"mjOBJ_{kind.upper()}"), i) for i in range(count)
        ]
        assert all(names), f"unnamed {kind}: {names}"
        assert len(set(names)) == len(names), f"duplicate {kind} names"


def test_timing_is_exactly_30_hz(physics):
    assert physics.model.opt.timestep == pytest.approx(layout.PHYSICS_TIMESTEP)
    assert physics.model.opt.timestep * physics.n_substeps == pytest.approx(1.0 / F.FPS)


def test_joint_ranges_match_layout_and_features(physics):
    m = physics.model
    assert m.joint("drawer/joint").range.tolist() == pytest.approx([0.0, layout.DRAWER_TRAVEL])
    assert m.joint("door/joint").range.tolist() == pytest.approx([0.0, layout.DOOR_TRAVEL])
    for color in layout.BUTTON_NAMES:
        assert m.joint(f"buttons/{color}_joint").range.tolist() == pytest.approx([0.0, layout.BUTTON_TRAVEL])
    for finger in ("left", "right"):
        assert m.joint(f"gripper/{finger}_finger_joint").range.tolist() == pytest.approx(
            list(layout.FINGER_RANGE)
        )
    # the observation bounds contain the joint ranges
    env_low, env_high = (
        dict(zip(F.ENV_NAMES, F.ENV_LOW, strict=True)),
        dict(zip(F.ENV_NAMES, F.ENV_HIGH, strict=True)),
    )
    assert env_low["drawer"] <= 0 and env_high["drawer"] >= layout.DRAWER_TRAVEL
    assert env_low["door"] <= 0 and env_high["door"] >= layout.DOOR_TRAVEL
    assert env_high["button_red"] >= layout.BUTTON_TRAVEL


def test_block_size_mass_and_fit(physics):
    m = physics.model
    geom = m.geom("block/geom")
    assert geom.size.tolist() == pytest.approx(list(layout.BLOCK_HALF_SIZE))
    assert m.body("block").mass[0] == pytest.approx(layout.BLOCK_MASS)
    max_opening = 2 * layout.FINGER_RANGE[1]
    assert 2 * layout.BLOCK_HALF_SIZE[1] < max_opening  # graspable flat and upright (square cross-section)
    drawer_width = layout.DRAWER_INNER_X[1] - layout.DRAWER_INNER_X[0]
    assert 2 * layout.BLOCK_HALF_SIZE[0] < drawer_width
    assert 2 * layout.BLOCK_HALF_SIZE[0] < layout.SHELF_INNER_Y[1] - layout.SHELF_INNER_Y[0]


def test_home_keyframe_matches_layout(physics):
    physics.reset_home()
    np.testing.assert_allclose(physics.arm_qpos(), layout.HOME_ARM_QPOS)
    np.testing.assert_allclose(physics.ee_pos(), layout.HOME_EE_POS, atol=2e-4)
    np.testing.assert_allclose(physics.ee_xmat().reshape(3, 3), layout.HOME_EE_ROT, atol=1e-3)
    obs = physics.observation_vector()
    np.testing.assert_allclose(obs[3:6], 0.0, atol=1e-3)  # home reads ~0 Euler angles


def test_drawer_and_shelf_geometry_matches_layout(physics):
    m = physics.model
    physics.reset_home()
    floor = physics.data.geom("drawer/floor")
    top = floor.xpos[2] + m.geom("drawer/floor").size[2]
    assert top == pytest.approx(layout.DRAWER_FLOOR_Z, abs=1e-6)
    side = physics.data.geom("shelf/side_right")
    assert side.xpos[1] + m.geom("shelf/side_right").size[1] == pytest.approx(layout.SHELF_INNER_Y[0])
    cabinet = physics.data.geom("cabinet/body")
    assert cabinet.xpos[2] + m.geom("cabinet/body").size[2] == pytest.approx(layout.CABINET_TOP_Z)
    desk = physics.data.geom("desk/top")
    assert desk.xpos[2] + m.geom("desk/top").size[2] == pytest.approx(F.DESK_HEIGHT)
    assert desk.xpos[1] - m.geom("desk/top").size[1] == pytest.approx(layout.DESK_Y[0])
    handle = physics.data.geom("door/handle")
    assert handle.xpos[0] == pytest.approx(layout.DOOR_HANDLE_X)


def test_raw_scene_steps_one_second_under_random_ctrl_without_warnings():
    """menagerie-style model test: 1 s of pseudo-random actuator targets, no warnings, finite state."""
    model = mujoco.MjModel.from_xml_path(str(SCENE_XML))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    rng = np.random.default_rng(0)
    low, high = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    home = data.ctrl.copy()
    for _ in range(F.FPS):
        data.ctrl[:] = np.clip(home + rng.normal(0, 0.05, model.nu), low, high)
        mujoco.mj_step(model, data, 16)
    assert data.warning.number.sum() == 0
    assert np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()


def test_fingertips_sit_below_the_ee_point_as_layout_says(physics):
    physics.reset_home()  # pointing down: the pads' long axis is vertical
    ee_z = physics.ee_pos()[2]
    for pad in ("gripper/left_pad", "gripper/right_pad"):
        tip_z = physics.data.geom(pad).xpos[2] - physics.model.geom(pad).size[2]
        assert ee_z - tip_z == pytest.approx(layout.FINGERTIP_BELOW_EE, abs=5e-4)
