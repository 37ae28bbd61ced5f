"""SceneState: the frozen snapshot a task predicate may read, and its exact 19-D vector form.

Everything here is computable from the 19-D observation (robot 8 + environment 11, see
:mod:`lerobot_play.datasets.features`), so predicates evaluated on live snapshots and on dataset frames
agree exactly. The light states are carried along for display and checks but are *not* part of the vector,
and predicates must not read them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lerobot_play.datasets.features import ENV_DIM, FULL_STATE_DIM, STATE_DIM

# Slices of the 19-D vector (robot 8 then environment 11).
_EE_POS = slice(0, 3)
_EE_EULER = slice(3, 6)
_FINGERS = slice(6, 8)
_BLOCK_POS = slice(STATE_DIM + 0, STATE_DIM + 3)
_BLOCK_EULER = slice(STATE_DIM + 3, STATE_DIM + 6)
_DOOR = STATE_DIM + 6
_DRAWER = STATE_DIM + 7
_BUTTONS = slice(STATE_DIM + 8, STATE_DIM + 11)
_ENV_BLOCK_EULER = slice(3, 6)
"""The block's Euler angles in the 11-D environment state."""


@dataclass(frozen=True, eq=False)
class SceneState:
    """One snapshot of the Playroom, in the units of the observation (metres, radians).

    Attributes:
        ee_pos: end-effector position (3,), world frame.
        ee_euler: end-effector orientation relative to the home frame as (roll, pitch, yaw), in the EE
            convention of :func:`ee_euler_to_matrix` (3,).
        fingers: left and right finger openings (2,).
        block_pos: block centre (3,).
        block_euler: block orientation as (roll, pitch, yaw), extrinsic xyz Euler angles
            (:func:`block_euler_to_matrix`) (3,).
        door: sliding-door position (0 = fully left).
        drawer: drawer opening (0 = closed).
        buttons: red, green, blue button displacements (3,), 0 = up.
        lights: red, green, blue light states, or None when unknown (e.g. rebuilt from a dataset vector).
    """

    ee_pos: np.ndarray
    ee_euler: np.ndarray
    fingers: np.ndarray
    block_pos: np.ndarray
    block_euler: np.ndarray
    door: float
    drawer: float
    buttons: np.ndarray
    lights: tuple[bool, bool, bool] | None = None

    @classmethod
    def from_vector(cls, vector: np.ndarray, lights: tuple[bool, bool, bool] | None = None) -> SceneState:
        """Build a snapshot from a 19-D state vector (robot 8 + environment 11).

        Raises:
            ValueError: if ``vector`` does not hold 19 finite numbers.
        """
        v = np.asarray(vector, dtype=np.float64)
        if v.shape != (FULL_STATE_DIM,):
            raise ValueError(f"vector: expected shape ({FULL_STATE_DIM},), got {v.shape}")
        if not np.isfinite(v).all():
            raise ValueError(f"vector: expected finite values, got {v.tolist()}")
        return cls._from_trusted(v, lights)

    @classmethod
    def _from_trusted(cls, v: np.ndarray, lights: tuple[bool, bool, bool] | None = None) -> SceneState:
        """Views into a float64 (19,) vector already known to be valid."""
        return cls._of_views(cls._vector_views(v), float(v[_DOOR]), float(v[_DRAWER]), lights)

    @staticmethod
    def _vector_views(v: np.ndarray) -> tuple[np.ndarray, ...]:
        """The array fields' views into a 19-D vector: ee_pos, ee_euler, fingers, block_pos, block_euler,
        buttons."""
        return v[_EE_POS], v[_EE_EULER], v[_FINGERS], v[_BLOCK_POS], v[_BLOCK_EULER], v[_BUTTONS]

    @classmethod
    def _of_views(
        cls,
        views: tuple[np.ndarray, ...],
        door: float,
        drawer: float,
        lights: tuple[bool, bool, bool] | None = None,
    ) -> SceneState:
        """A snapshot of :meth:`_vector_views` of a valid vector, with its door and drawer entries as floats
        (the env's per-step fast path: views made once into its state buffer).

        The fields are set without the dataclass ``__init__``, whose nine frozen-field writes cost about 2 us;
        the snapshot is the same.
        """
        ee_pos, ee_euler, fingers, block_pos, block_euler, buttons = views
        state = object.__new__(cls)
        fields = {
            "ee_pos": ee_pos,
            "ee_euler": ee_euler,
            "fingers": fingers,
            "block_pos": block_pos,
            "block_euler": block_euler,
            "door": door,
            "drawer": drawer,
            "buttons": buttons,
            "lights": lights,
        }
        object.__setattr__(state, "__dict__", fields)
        return state

    @classmethod
    def from_observation(cls, agent_pos: np.ndarray, environment_state: np.ndarray) -> SceneState:
        """Build a snapshot from the env's ``agent_pos`` (8,) and ``environment_state`` (11,)."""
        if (
            isinstance(agent_pos, np.ndarray)
            and isinstance(environment_state, np.ndarray)
            and agent_pos.size == STATE_DIM
            and environment_state.size == ENV_DIM
            and agent_pos.dtype.kind == environment_state.dtype.kind == "f"
        ):  # the per-step path (the play operator, every step): one concatenation, one check
            v = np.concatenate((agent_pos.ravel(), environment_state.ravel()), dtype=np.float64)
            if not np.logical_and.reduce(np.isfinite(v)):  # isfinite(v).all(), without its Python wrapper
                raise ValueError(f"vector: expected finite values, got {v.tolist()}")
            return cls._from_trusted(v)
        agent_pos = np.asarray(agent_pos, dtype=np.float64).reshape(-1)
        environment_state = np.asarray(environment_state, dtype=np.float64).reshape(-1)
        if agent_pos.shape != (STATE_DIM,) or environment_state.shape != (ENV_DIM,):
            raise ValueError(
                f"agent_pos/environment_state: expected shapes ({STATE_DIM},)/({ENV_DIM},), "
                f"got {agent_pos.shape}/{environment_state.shape}"
            )
        return cls.from_vector(np.concatenate([agent_pos, environment_state]))

    def agent_pos(self) -> np.ndarray:
        """The 8-D robot state (end-effector position, Euler angles, fingers): ``to_vector()[:8]``."""
        return np.concatenate((self.ee_pos, self.ee_euler, self.fingers), dtype=np.float64)

    def to_vector(self) -> np.ndarray:
        """The 19-D float64 vector (robot 8 + environment 11) in the order of ``FULL_STATE_NAMES``."""
        return np.concatenate(
            [
                self.ee_pos,
                self.ee_euler,
                self.fingers,
                self.block_pos,
                self.block_euler,
                [self.door, self.drawer],
                self.buttons,
            ]
        ).astype(np.float64)

    def block_rotation(self) -> np.ndarray:
        """Block rotation matrix (world from block) from its Euler angles."""
        return block_euler_to_matrix(self.block_euler)

    def block_long_axis_up(self) -> float:
        """|cos| of the angle between the block's long axis and world z (1 = upright, 0 = flat)."""
        # the long axis is the block's local x: its z component is R[2, 0] = -sin(pitch)
        return abs(math.sin(float(self.block_euler[1])))

    def block_yaw_axis(self) -> tuple[float, float]:
        """The block's long axis projected on the desk plane, as a unit 2-vector (zeros if upright)."""
        # R[0:2, 0] = cos(pitch) * (cos(yaw), sin(yaw))
        cp = math.cos(float(self.block_euler[1]))
        if abs(cp) < 1e-9:
            return 0.0, 0.0
        yaw = float(self.block_euler[2])
        sign = 1.0 if cp > 0 else -1.0
        return sign * math.cos(yaw), sign * math.sin(yaw)


def euler_xyz_to_matrix(euler: np.ndarray) -> np.ndarray:
    """Rotation matrix of extrinsic xyz Euler angles (roll about x, then pitch about y, then yaw about z):
    R = Rz(yaw) Ry(pitch) Rx(roll). The block's convention (:func:`block_euler_to_matrix`), and the EE's
    before ``playroom-obs-v2`` (:func:`lerobot_play.envs.playroom.suite.convert_ee_euler_v1_to_v2`)."""
    roll, pitch, yaw = (float(a) for a in euler)
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def matrix_to_euler_xyz(r: np.ndarray) -> tuple[float, float, float]:
    """Extrinsic xyz Euler angles (roll, pitch, yaw) of a 3x3 rotation matrix (any row-major sequence);
    roll and yaw in [-pi, pi], pitch in [-pi/2, pi/2]."""
    r = np.asarray(r, dtype=np.float64).reshape(9)
    return _euler_xyz_from_rowmajor(r)


def _euler_xyz_from_rowmajor(r) -> tuple[float, float, float]:
    # r: row-major 3x3 (indexable, 9 entries); R = Rz(yaw) Ry(pitch) Rx(roll).
    sp = -r[6]
    sp = 1.0 if sp > 1.0 else (-1.0 if sp < -1.0 else sp)
    pitch = math.asin(sp)
    if abs(sp) > _GIMBAL_LOCK_SIN:
        # pitch = +-90 deg: only yaw -+ roll is defined; report roll = 0 (the matrix stays exact).
        return 0.0, pitch, math.atan2(-r[1], r[4])
    return math.atan2(r[7], r[8]), pitch, math.atan2(r[3], r[0])


# The block: extrinsic xyz. It can tumble to any orientation, so no Euler convention keeps its
# singularity (pitch = +-pi/2, an upright block) out of reach; these names say which object they are for.
block_euler_to_matrix = euler_xyz_to_matrix
matrix_to_block_euler = matrix_to_euler_xyz
_block_euler_from_rowmajor = _euler_xyz_from_rowmajor


def block_rotation_6d(euler: np.ndarray) -> np.ndarray:
    """The block's ``observation.block_rotation`` (6,) float64: R[:, 0] then R[:, 1] of
    ``R = block_euler_to_matrix(euler)`` (world from block), the 6-D rotation representation of Zhou et al.
    2019. The matrix is exact at every orientation, gimbal lock included, so these six numbers are a
    continuous function of the block's orientation where its Euler angles wrap or jump."""
    return np.array(_block_rotation_columns(*(float(a) for a in euler)))


def block_rotation_feature(environment_state: np.ndarray) -> np.ndarray:
    """``observation.block_rotation`` (6,) float32 of an 11-D environment state, as every producer writes it:
    :func:`block_rotation_6d` of the block's angles rounded to float32 first (as a dataset stores them), so
    ``block_rotation_feature(ds_environment_state)`` gives a dataset's column back bit for bit."""
    roll, pitch, yaw = np.asarray(environment_state, dtype=np.float32)[_ENV_BLOCK_EULER].tolist()
    return np.array(_block_rotation_columns(roll, pitch, yaw), dtype=np.float32)


def _block_rotation_columns(roll: float, pitch: float, yaw: float) -> tuple[float, ...]:
    # the entries of euler_xyz_to_matrix's first two columns, by the same operations (so the same floats)
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (cy * cp, sy * cp, -sp, cy * sp * sr - sy * cr, sy * sp * sr + cy * cr, cp * sr)


def ee_euler_to_matrix(euler: np.ndarray) -> np.ndarray:
    """Rotation matrix (relative to the home frame) of the end effector's (roll, pitch, yaw).

    R = Rz(yaw) Rx(roll) Ry(pitch): intrinsic z-x-y, i.e. turn by yaw about z, then by roll about the new
    x, then by pitch about the newest y (the fingers' closing axis). Roll, the middle angle, carries the
    singularity (roll = +-pi/2); pitch is reported in [-5pi/4, 3pi/4) and yaw in [-pi, pi]. In 144
    minutes of scripted play (seeds 0, 3, 5, 7, 11; docs/playroom.md) |roll| <= 0.71, pitch stays in
    [-3.10, 1.54] (0.8 rad from its cut on either side) and yaw in [-2.95, 3.09]: the hand's heading
    spans almost the whole circle (the solvers command |yaw| <= pi - 0.15), so no cut keeps clear of it
    by more. See
    ``OBS_CONVENTION_VERSION`` in :mod:`lerobot_play.datasets.features`.
    """
    roll, pitch, yaw = (float(a) for a in euler)
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp - sy * sr * sp, -sy * cr, cy * sp + sy * sr * cp],
            [sy * cp + cy * sr * sp, cy * cr, sy * sp - cy * sr * cp],
            [-cr * sp, sr, cr * cp],
        ]
    )


def matrix_to_ee_euler(r: np.ndarray) -> tuple[float, float, float]:
    """The end effector's (roll, pitch, yaw) of a 3x3 rotation matrix relative to the home frame (any
    row-major sequence): the inverse of :func:`ee_euler_to_matrix`, roll in [-pi/2, pi/2], pitch in
    [-5pi/4, 3pi/4), yaw in [-pi, pi]."""
    r = np.asarray(r, dtype=np.float64).reshape(9)
    return _ee_euler_from_rowmajor(r)


def _ee_euler_from_rowmajor(r) -> tuple[float, float, float]:
    # r: row-major 3x3 (indexable, 9 entries); R = Rz(yaw) Rx(roll) Ry(pitch).
    sr = r[7]
    sr = 1.0 if sr > 1.0 else (-1.0 if sr < -1.0 else sr)
    roll = math.asin(sr)
    if abs(sr) > _GIMBAL_LOCK_SIN:
        # roll = +-90 deg: only yaw +- pitch is defined; report pitch = 0 (the matrix stays exact).
        return roll, 0.0, math.atan2(r[3], r[0])
    pitch = math.atan2(-r[6], r[8])
    if pitch >= _EE_PITCH_CUT:
        pitch -= _TWO_PI
    return roll, pitch, math.atan2(-r[1], r[4])


_GIMBAL_LOCK_SIN = 1.0 - 1e-9
"""|sin| of the middle angle above which an Euler decomposition is treated as gimbal-locked."""
_EE_PITCH_CUT = 0.75 * math.pi
"""Branch cut of the EE pitch: it is reported in [_EE_PITCH_CUT - 2 pi, _EE_PITCH_CUT)."""
_TWO_PI = 2.0 * math.pi
