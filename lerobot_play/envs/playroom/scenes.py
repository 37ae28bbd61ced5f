"""Scene randomisation: place the block, the fixtures, the lights and the arm for resets.

Every function draws from the ``rng`` it is given (the env's ``np_random``) and edits the scene only
through :class:`PlayroomPhysics` accessors; call :func:`finish` afterwards to zero velocities and recompute
derived quantities. Task start distributions (``tasks.py``) compose these helpers.
"""

from __future__ import annotations

import math

import numpy as np

from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.physics import PlayroomPhysics

ARM_JOINT_NOISE = 0.04
"""Half-width of the uniform noise added to each arm joint of the home pose at reset (rad)."""
FINGER_START_RANGE = (0.03, 0.04)
"""Range of the finger openings at reset (m)."""
SETTLE_STEPS = 4
"""Control steps the scene is simulated after placement so contacts settle before the start snapshot."""
_PLACEMENT_CLEARANCE = 0.0005
"""Gap left under a placed block so it starts just out of contact and settles onto its support (m)."""
DRAWER_BLOCK_OPENING = (0.13, 0.15)
"""Drawer opening range when the block is placed in the drawer (m)."""
_FINGER_CLEARANCE = 0.05
"""Distance kept between the block centre and the drawer's front panel (m): room for an open finger."""


def yaw_quat(yaw: float) -> np.ndarray:
    """Quaternion (w, x, y, z) of a rotation about world z."""
    return np.array([math.cos(0.5 * yaw), 0.0, 0.0, math.sin(0.5 * yaw)])


def upright_quat(yaw: float) -> np.ndarray:
    """Quaternion of the block standing on an end (long axis up), then turned by ``yaw`` about z."""
    stand = np.array([math.cos(-math.pi / 4), 0.0, math.sin(-math.pi / 4), 0.0])  # -90 deg about y
    return _quat_mul(yaw_quat(yaw), stand)


def place_block_on_desk(
    rng: np.random.Generator,
    physics: PlayroomPhysics,
    upright: bool = False,
    x_range: tuple[float, float] = layout.BLOCK_PLAY_X,
    y_range: tuple[float, float] = layout.BLOCK_PLAY_Y,
    yaw: float | None = None,
) -> None:
    """Put the block at rest on the desk, flat or upright, uniformly in the given region."""
    yaw = float(rng.uniform(-math.pi, math.pi)) if yaw is None else yaw
    x, y = rng.uniform(*x_range), rng.uniform(*y_range)
    if upright:
        physics.set_block_pose([x, y, layout.BLOCK_UPRIGHT_Z + _PLACEMENT_CLEARANCE], upright_quat(yaw))
    else:
        physics.set_block_pose([x, y, layout.BLOCK_FLAT_Z + _PLACEMENT_CLEARANCE], yaw_quat(yaw))


def place_block_in_drawer(rng: np.random.Generator, physics: PlayroomPhysics) -> None:
    """Open the drawer (``DRAWER_BLOCK_OPENING``) and lay the block flat in its exposed part, long axis along x."""
    drawer = rng.uniform(*DRAWER_BLOCK_OPENING)
    physics.set_fixtures(physics.door_position(), drawer)
    x0, x1 = layout.DRAWER_INNER_X
    y_lo = layout.DRAWER_INNER_Y_CLOSED[0] - drawer  # inner face of the front panel
    half_x, half_y = layout.BLOCK_HALF_SIZE[0], layout.BLOCK_HALF_SIZE[1]
    x = rng.uniform(x0 + half_x + 0.01, x1 - half_x - 0.01)  # long axis along x
    # leave room for an open finger (0.05 m from the gripper centre) on both sides of the block
    y = rng.uniform(y_lo + _FINGER_CLEARANCE, layout.DESK_Y[0] - half_y - 0.02)
    z = layout.DRAWER_FLOOR_Z + layout.BLOCK_HALF_SIZE[2] + _PLACEMENT_CLEARANCE
    physics.set_block_pose([x, y, z], yaw_quat(float(rng.uniform(-0.15, 0.15))))


def place_block_in_shelf(rng: np.random.Generator, physics: PlayroomPhysics) -> None:
    """Lay the block flat inside the shelf cubby, long axis roughly along y."""
    x0, x1 = layout.SHELF_INNER_X
    y0, y1 = layout.SHELF_INNER_Y
    half_x, half_y = layout.BLOCK_HALF_SIZE[0], layout.BLOCK_HALF_SIZE[1]
    x = rng.uniform(x0 + half_y + 0.03, x1 - half_y - 0.02)
    y = rng.uniform(y0 + half_x + 0.05, y1 - half_x - 0.05)
    z = layout.CABINET_TOP_Z + layout.BLOCK_HALF_SIZE[2] + _PLACEMENT_CLEARANCE
    physics.set_block_pose([x, y, z], yaw_quat(math.pi / 2 + float(rng.uniform(-0.2, 0.2))))


def randomize_fixtures(
    rng: np.random.Generator,
    physics: PlayroomPhysics,
    door: tuple[float, float] = (0.0, layout.DOOR_TRAVEL),
    drawer: tuple[float, float] = (0.0, layout.DRAWER_TRAVEL),
) -> None:
    """Draw the door and drawer positions uniformly in the given ranges (m)."""
    physics.set_fixtures(float(rng.uniform(*door)), float(rng.uniform(*drawer)))


def randomize_lights(rng: np.random.Generator, physics: PlayroomPhysics) -> None:
    """Switch each light on or off with probability 1/2."""
    physics.set_lights(rng.integers(0, 2, size=3).astype(bool))


def arm_home_with_noise(
    rng: np.random.Generator, physics: PlayroomPhysics, noise: float = ARM_JOINT_NOISE
) -> None:
    """Put the arm at the home pose plus uniform joint noise, fingers open."""
    q = layout.HOME_ARM_QPOS + rng.uniform(-noise, noise, size=7)
    physics.set_arm(q, rng.uniform(*FINGER_START_RANGE, size=2))


def arm_neutral(physics: PlayroomPhysics) -> None:
    """Put the arm exactly at the neutral (home) pose with the fingers fully open (MCIL protocol)."""
    physics.set_arm(layout.HOME_ARM_QPOS.copy(), np.full(2, layout.FINGER_RANGE[1]))


def sample_play_scene(rng: np.random.Generator, physics: PlayroomPhysics) -> None:
    """A free-play scene: random fixtures and lights; block on the desk (flat 60 %, upright 20 %), in the
    drawer (10 %) or in the shelf (10 %); arm at home with small noise."""
    physics.reset_home()
    randomize_fixtures(rng, physics)
    randomize_lights(rng, physics)
    u = rng.uniform()
    if u < 0.6:
        place_block_on_desk(rng, physics)
    elif u < 0.8:
        place_block_on_desk(rng, physics, upright=True)
    elif u < 0.9:
        place_block_in_drawer(rng, physics)
    else:
        place_block_in_shelf(rng, physics)
    arm_home_with_noise(rng, physics)


def finish(physics: PlayroomPhysics, settle_steps: int = SETTLE_STEPS) -> None:
    """Zero velocities, recompute, and let contacts settle for a few control steps."""
    physics.zero_velocities()
    physics.forward()
    physics.settle(settle_steps)


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )
