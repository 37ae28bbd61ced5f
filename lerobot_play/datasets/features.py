"""The one schema of lerobot-play: every observation and action dimension, with its unit and range.

The env (observation and action spaces), the dataset writers, the policies and the tests all import these
names, so a dimension is defined once. Frames are in the world frame of the Playroom (metres, radians):
x points from the robot base towards the cabinet, y to the robot's left, z up; the desk top is at
``DESK_HEIGHT``.

Observation, 19-D, as in the paper:
- ``observation.state`` (8): end-effector position (3), end-effector orientation as Euler angles (3),
  the two finger openings (2). The orientation is taken *relative to the home "gripper pointing down"
  frame*, so the home pose reads (0, 0, 0), and composed as R = Rz(yaw) Rx(roll) Ry(pitch) with pitch in
  [-5pi/4, 3pi/4) (:data:`OBS_CONVENTION_VERSION`), which puts the singularity (roll = +-pi/2) and the
  wraps outside what the arm reaches in play, so the angles are continuous.
- ``observation.environment_state`` (11): block position (3), block Euler angles (3), sliding-door
  position, drawer position, and the three button displacements.

Beside it every written play dataset has ``observation.block_rotation`` (6): the block's orientation as the
first two columns of its rotation matrix (Zhou et al. 2019), the exact rotation that the block's Euler
angles name (``state.block_rotation_6d``). The block tumbles to any orientation, so its Euler angles wrap
and pass through gimbal lock; these six numbers change as smoothly as the block turns. It is derived from
the 19-D state, so the play policies do not read it (:data:`DERIVED_FEATURES`).

Action, 8-D float32, applied for one 1/30 s control step: a change of the end-effector target position
(3), a change of its orientation (3, an axis-angle increment in the world frame), and a change of the two
finger targets (2). Finite actions outside ``ACTION_LOW``/``ACTION_HIGH`` are clipped to the bounds;
NaN/inf actions are an error.

Joint-limited dimensions (fingers, door, drawer, buttons) have bounds a few millimetres wider than their
joint ranges: MuJoCo's soft joint limits let a pushed joint overshoot its range very slightly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FPS = 30
"""Control rate of the env and the frame rate of every dataset (Hz)."""

DESK_HEIGHT = 0.0
"""Height of the desk top in the world frame (m)."""


@dataclass(frozen=True)
class Dim:
    """One named dimension of an observation or action vector."""

    name: str
    unit: str
    low: float
    high: float
    doc: str


def _box(dims: tuple[Dim, ...]) -> tuple[np.ndarray, np.ndarray]:
    low = np.array([d.low for d in dims], dtype=np.float32)
    high = np.array([d.high for d in dims], dtype=np.float32)
    return low, high


_PI = float(np.pi)

OBS_CONVENTION_VERSION = "playroom-obs-v2"
"""Version of the 19-D observation's conventions. ``playroom-obs-v2``: the end-effector angles are
R_rel = Rz(ee_yaw) Rx(ee_roll) Ry(ee_pitch), ee_pitch in [-5pi/4, 3pi/4) (``state.ee_euler_to_matrix``);
``playroom-obs-v1`` composed them as the block's, R = Rz(yaw) Ry(pitch) Rx(roll), whose pitch = -pi/2
singularity play reaches. The block's angles are the same in both. Datasets stamp it in
``meta/info.json`` (``features.producer.info``), suites and chains in their manifests; convert v1 goal
vectors with ``lerobot_play.envs.playroom.suite.convert_states_v1_to_v2``."""

# Robot proprioception, `observation.state` (env key `agent_pos`).
STATE_DIMS: tuple[Dim, ...] = (
    Dim("ee_x", "m", -1.0, 1.5, "end-effector (between the fingertips) position, world x"),
    Dim("ee_y", "m", -1.0, 1.0, "end-effector position, world y"),
    Dim("ee_z", "m", -0.2, 1.5, "end-effector position, world z"),
    Dim(
        "ee_roll",
        "rad",
        -_PI / 2,
        _PI / 2,
        "end-effector orientation vs. the home frame, about x; R = Rz(yaw) Rx(roll) Ry(pitch)",
    ),
    Dim("ee_pitch", "rad", -1.25 * _PI, 0.75 * _PI, "end-effector orientation vs. the home frame, about y"),
    Dim("ee_yaw", "rad", -_PI, _PI, "end-effector orientation vs. the home frame, about z"),
    Dim(
        "finger_left",
        "m",
        -0.002,
        0.042,
        "left finger opening from the gripper centre line (joint range 0..0.04)",
    ),
    Dim("finger_right", "m", -0.002, 0.042, "right finger opening from the gripper centre line (0..0.04)"),
)

# Objects in the scene, `observation.environment_state` (env key `environment_state`).
ENV_DIMS: tuple[Dim, ...] = (
    Dim("block_x", "m", -1.0, 1.5, "block centre, world x"),
    Dim("block_y", "m", -1.0, 1.0, "block centre, world y"),
    Dim("block_z", "m", -0.2, 1.5, "block centre, world z"),
    Dim("block_roll", "rad", -_PI, _PI, "block orientation, Euler x; R = Rz(yaw) Ry(pitch) Rx(roll)"),
    Dim("block_pitch", "rad", -_PI, _PI, "block orientation, Euler y"),
    Dim("block_yaw", "rad", -_PI, _PI, "block orientation, Euler z"),
    Dim(
        "door",
        "m",
        -0.005,
        0.285,
        "sliding-door position along its rail (0 = fully left/closed, 0.28 = right)",
    ),
    Dim("drawer", "m", -0.005, 0.155, "drawer opening (0 = closed, 0.15 = fully open)"),
    Dim("button_red", "m", -0.002, 0.017, "red button displacement (0 = up, at rest; travel 0.015)"),
    Dim("button_green", "m", -0.002, 0.017, "green button displacement"),
    Dim("button_blue", "m", -0.002, 0.017, "blue button displacement"),
)

# The block's orientation without wraps or gimbal lock, `observation.block_rotation`: R[:, 0] then R[:, 1]
# of R = Rz(block_yaw) Ry(block_pitch) Rx(block_roll), world from block (`state.block_rotation_6d`).
BLOCK_ROTATION_DIMS: tuple[Dim, ...] = (
    Dim(
        "block_r00",
        "1",
        -1.0,
        1.0,
        "block rotation R[0, 0] (R = Rz(yaw) Ry(pitch) Rx(roll), world from block): world x of its long "
        "(local x) axis",
    ),
    Dim("block_r10", "1", -1.0, 1.0, "block rotation R[1, 0]: world y of the block's long axis"),
    Dim("block_r20", "1", -1.0, 1.0, "block rotation R[2, 0]: world z of the block's long axis"),
    Dim("block_r01", "1", -1.0, 1.0, "block rotation R[0, 1]: world x of the block's local y axis"),
    Dim("block_r11", "1", -1.0, 1.0, "block rotation R[1, 1]: world y of the block's local y axis"),
    Dim("block_r21", "1", -1.0, 1.0, "block rotation R[2, 1]: world z of the block's local y axis"),
)

ACTION_DIMS: tuple[Dim, ...] = (
    Dim("d_ee_x", "m/step", -0.02, 0.02, "change of the end-effector target, world x"),
    Dim("d_ee_y", "m/step", -0.02, 0.02, "change of the end-effector target, world y"),
    Dim("d_ee_z", "m/step", -0.02, 0.02, "change of the end-effector target, world z"),
    Dim("d_ee_rx", "rad/step", -0.1, 0.1, "rotation increment of the target about world x"),
    Dim("d_ee_ry", "rad/step", -0.1, 0.1, "rotation increment of the target about world y"),
    Dim("d_ee_rz", "rad/step", -0.1, 0.1, "rotation increment of the target about world z"),
    Dim("d_finger_left", "m/step", -0.005, 0.005, "change of the left finger target opening"),
    Dim("d_finger_right", "m/step", -0.005, 0.005, "change of the right finger target opening"),
)

STATE_NAMES: tuple[str, ...] = tuple(d.name for d in STATE_DIMS)
ENV_NAMES: tuple[str, ...] = tuple(d.name for d in ENV_DIMS)
ACTION_NAMES: tuple[str, ...] = tuple(d.name for d in ACTION_DIMS)
BLOCK_ROTATION_NAMES: tuple[str, ...] = tuple(d.name for d in BLOCK_ROTATION_DIMS)
FULL_STATE_NAMES: tuple[str, ...] = STATE_NAMES + ENV_NAMES
"""The 19-D state (robot 8 + environment 11) that Play-BC reads and goals are expressed in."""

STATE_DIM = len(STATE_DIMS)  # 8
ENV_DIM = len(ENV_DIMS)  # 11
FULL_STATE_DIM = STATE_DIM + ENV_DIM  # 19
ACTION_DIM = len(ACTION_DIMS)  # 8
BLOCK_ROTATION_DIM = len(BLOCK_ROTATION_DIMS)  # 6

STATE_LOW, STATE_HIGH = _box(STATE_DIMS)
ENV_LOW, ENV_HIGH = _box(ENV_DIMS)
ACTION_LOW, ACTION_HIGH = _box(ACTION_DIMS)
MAX_EXECUTION_NOISE = round(float(ACTION_HIGH[0]), 9)
"""Largest std of the recorder's execution noise (``lerobot-play record --execution_noise``): the position
action bound (m per step)."""

# Dataset / policy keys (LeRobot conventions) and the raw env observation keys they come from.
OBS_STATE = "observation.state"
OBS_ENV_STATE = "observation.environment_state"
OBS_GOAL = "observation.goal"
OBS_BLOCK_ROTATION = "observation.block_rotation"
DERIVED_FEATURES: tuple[str, ...] = (OBS_BLOCK_ROTATION,)
"""Observation features of a play dataset that are functions of the 19-D state: written for the users and
checkers of a dataset, left out of the play policies' inputs (a dataset written without them trains the same
policy)."""
OBS_IMAGES_PREFIX = "observation.images."
ACTION = "action"
ENV_KEY_STATE = "agent_pos"
ENV_KEY_ENV_STATE = "environment_state"
ENV_KEY_GOAL = "goal"
ENV_KEY_PIXELS = "pixels"
ENV_KEY_OVERVIEW = "overview"

# Where an episode came from, stored per frame in the `source` column (see datasets/README in docs).
SOURCE_KEY = "source"
SOURCES: tuple[str, ...] = ("human", "cloned", "random")


EPISODE_SEED_KEY = "episode_seed"
"""Per-frame column: the seed of the scene reset the frame's episode started from."""
PRODUCER_KEY = "producer"
"""Per-frame column: id of what produced the frame (operator version, policy checkpoint, ...)."""
BEHAVIOUR_KEY = "behaviour"
"""Per-frame column: what the producer was doing at the frame. For the scripted operator its behaviour (a
task name, a free-play or skill behaviour, ``rest``, ``tidy_*``); ``cloned``, ``random`` or ``teleop`` for
the producers that have no behaviours."""
ATTEMPT_INDEX_KEY = "attempt_index"
"""Per-frame column: the index of the producer's behaviour among those it started in its run (the same for
every frame of one behaviour); ``NO_ATTEMPT`` for the producers that have no behaviours."""
NO_ATTEMPT = -1
BLOCK_ROTATION_FEATURE: dict = {
    "dtype": "float32",
    "shape": (BLOCK_ROTATION_DIM,),
    "names": list(BLOCK_ROTATION_NAMES),
}
"""The LeRobotDataset feature :data:`OBS_BLOCK_ROTATION`."""
PROVENANCE_FEATURES: dict[str, dict] = {
    EPISODE_SEED_KEY: {"dtype": "int64", "shape": (1,), "names": None},
    PRODUCER_KEY: {"dtype": "string", "shape": (1,), "names": None},
    BEHAVIOUR_KEY: {"dtype": "string", "shape": (1,), "names": None},
    ATTEMPT_INDEX_KEY: {"dtype": "int64", "shape": (1,), "names": None},
}
"""The provenance columns every written play dataset carries (``dataset_features(provenance=True)``)."""


def dataset_features(
    camera_names: tuple[str, ...] = (),
    image_size: tuple[int, int] = (128, 128),
    *,
    provenance: bool = False,
    block_rotation: bool = False,
) -> dict:
    """LeRobotDataset ``features`` for a play dataset (state, environment state, action, source, cameras).

    Args:
        camera_names: cameras to store as ``observation.images.<name>`` videos; none by default.
        image_size: (height, width) of each camera image.
        provenance: also the :data:`PROVENANCE_FEATURES` columns (what ``datasets.writer`` writes); off
            for bare training datasets built frame by frame.
        block_rotation: also :data:`OBS_BLOCK_ROTATION` (what ``datasets.writer`` writes); off for bare
            training datasets, which then have the schema of datasets written before the feature existed.
    """
    features: dict[str, dict] = {
        OBS_STATE: {"dtype": "float32", "shape": (STATE_DIM,), "names": list(STATE_NAMES)},
        OBS_ENV_STATE: {"dtype": "float32", "shape": (ENV_DIM,), "names": list(ENV_NAMES)},
        ACTION: {"dtype": "float32", "shape": (ACTION_DIM,), "names": list(ACTION_NAMES)},
        SOURCE_KEY: {"dtype": "string", "shape": (1,), "names": None},
    }
    if block_rotation:
        features[OBS_BLOCK_ROTATION] = {**BLOCK_ROTATION_FEATURE, "names": list(BLOCK_ROTATION_NAMES)}
    if provenance:
        features.update(PROVENANCE_FEATURES)
    height, width = image_size
    for cam in camera_names:
        features[OBS_IMAGES_PREFIX + cam] = {
            "dtype": "video",
            "shape": (height, width, 3),
            "names": ["height", "width", "channels"],
        }
    return features


def markdown_table() -> str:
    """Every dimension as a markdown table (used by the README and docs)."""
    rows = ["| key | index | name | unit | range | meaning |", "|---|---|---|---|---|---|"]
    for key, dims in (
        (OBS_STATE, STATE_DIMS),
        (OBS_ENV_STATE, ENV_DIMS),
        (OBS_BLOCK_ROTATION, BLOCK_ROTATION_DIMS),
        (ACTION, ACTION_DIMS),
    ):
        for i, d in enumerate(dims):
            rows.append(f"| `{key}` | {i} | `{d.name}` | {d.unit} | [{d.low:g}, {d.high:g}] | {d.doc} |")
    return "\n".join(rows)
