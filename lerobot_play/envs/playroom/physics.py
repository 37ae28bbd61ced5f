"""The MuJoCo side of the Playroom: the only module that knows MJCF names.

:class:`PlayroomPhysics` loads ``assets/scene.xml``, caches every id/address it needs once, and offers
named accessors (block pose, drawer/door/button positions, lights, arm joints, end-effector pose and
Jacobian), a fast 19-D observation read, :meth:`PlayroomPhysics.snapshot` -> :class:`SceneState`, and
get/set of the full physics state (``mjSTATE_INTEGRATION``: time, qpos, qvel, act, warm start, ctrl and the
userdata that holds the light states), which is what task instances store.
"""

from __future__ import annotations

import math
from operator import itemgetter
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from lerobot_play.datasets.features import FULL_STATE_DIM, STATE_DIM
from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.engine_timers import engine_timers_off
from lerobot_play.envs.playroom.state import _GIMBAL_LOCK_SIN, SceneState, _ee_euler_from_rowmajor

ASSETS_DIR = Path(__file__).parent / "assets"
SCENE_XML = ASSETS_DIR / "scene.xml"

ARM_JOINTS = tuple(f"arm/joint{i}" for i in range(1, 8))
FINGER_JOINTS = ("gripper/left_finger_joint", "gripper/right_finger_joint")
BUTTON_JOINTS = tuple(f"buttons/{c}_joint" for c in layout.BUTTON_NAMES)
LIGHT_GEOMS = tuple(f"lights/{c}" for c in layout.BUTTON_NAMES)
EE_SITE = "gripper/ee"
BLOCK_JOINT = "block/free"
DOOR_JOINT = "door/joint"
DRAWER_JOINT = "drawer/joint"
CAMERAS = ("side", "opposite", "top")
"""Cameras: "side" looks from the robot's right, "opposite" from beyond the cabinet, "top" from above the desk."""

_STATE_SPEC = mujoco.mjtState.mjSTATE_INTEGRATION
_timers_off = engine_timers_off()
_timers_enter, _timers_exit = _timers_off.enter, _timers_off.exit
_mj_step, _mj_kinematics, _mj_com_pos = mujoco.mj_step, mujoco.mj_kinematics, mujoco.mj_comPos
_greater = np.greater
_SCENE_BOUNDS = tuple(zip(layout.SCENE_LOW.tolist(), layout.SCENE_HIGH.tolist(), strict=True))
_SANK_Z = layout.BLOCK_FLAT_Z - 0.01
_LIGHTS = slice(0, 3)  # userdata: light on/off
_LATCHES = slice(3, 6)  # userdata: button held past press depth
_LIGHT_ON_GAIN = 2.8  # rgb multiplier of a lit light over its "off" material colour
_LIGHT_EMISSION_ON = 1.0


class PhysicsUnstableError(RuntimeError):
    """Raised when the simulation diverges (NaN, MuJoCo warnings) or an object leaves the scene."""


class PlayroomPhysics:
    """MuJoCo model + data of the Playroom with named, allocation-free accessors.

    Args:
        xml_path: scene file to load (defaults to the packaged ``scene.xml``).
    """

    def __init__(self, xml_path: str | Path = SCENE_XML):
        self.model = mujoco.MjModel.from_xml_path(str(xml_path))
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.n_substeps = layout.N_SUBSTEPS
        self.engine_timers = False
        """Let MuJoCo fill ``data.timer`` during :meth:`step` (profiling); off by default, for speed."""
        jnt = lambda name: m.joint(name)  # noqa: E731
        self.arm_qadr = np.array([jnt(n).qposadr[0] for n in ARM_JOINTS])
        self.arm_dofadr = np.array([jnt(n).dofadr[0] for n in ARM_JOINTS])
        self.finger_qadr = np.array([jnt(n).qposadr[0] for n in FINGER_JOINTS])
        self.button_qadr = np.array([jnt(n).qposadr[0] for n in BUTTON_JOINTS])
        self.block_qadr = int(jnt(BLOCK_JOINT).qposadr[0])
        self.block_dofadr = int(jnt(BLOCK_JOINT).dofadr[0])
        self.door_qadr = int(jnt(DOOR_JOINT).qposadr[0])
        self.drawer_qadr = int(jnt(DRAWER_JOINT).qposadr[0])
        self.door_dofadr = int(jnt(DOOR_JOINT).dofadr[0])
        self.drawer_dofadr = int(jnt(DRAWER_JOINT).dofadr[0])
        # env-state joints read in one gather: door, drawer, 3 buttons
        self._fixture_qadr = np.array([self.door_qadr, self.drawer_qadr, *self.button_qadr])
        self.arm_range = np.array([m.jnt_range[jnt(n).id] for n in ARM_JOINTS])
        self.ee_site = m.site(EE_SITE).id
        self.light_geoms = np.array([m.geom(n).id for n in LIGHT_GEOMS])
        self.light_mats = np.array([m.geom_matid[g] for g in self.light_geoms])
        self._light_off_rgba = m.mat_rgba[self.light_mats].copy()
        self._light_on_rgba = np.clip(self._light_off_rgba * _LIGHT_ON_GAIN, 0.0, 1.0)
        self._light_on_rgba[:, 3] = 1.0
        self.home_key = m.key("home").id
        self.ctrl_arm = slice(0, 7)
        self.ctrl_fingers = slice(7, 9)
        self.arm_dof_slice = _contiguous(self.arm_dofadr, "arm dofs")
        self._arm_qslice = _contiguous(self.arm_qadr, "arm qpos")
        self._finger_qslice = _contiguous(self.finger_qadr, "finger qpos")
        self._warnings_seen = 0
        # cached array views into mjData (stable for the lifetime of self.data)
        d = self.data
        self._qpos = d.qpos
        self._ctrl = d.ctrl
        self._userdata = d.userdata
        self._site_xpos = d.site_xpos
        self._site_xmat = d.site_xmat
        self._warning = d.warning
        self._warning_number = d.warning.number  # a view: counts of each mjtWarning
        self._ee_xpos = d.site_xpos[self.ee_site]
        self._ee_xmat = d.site_xmat[self.ee_site]
        self._latches = d.userdata[_LATCHES]
        self._lights_u = d.userdata[_LIGHTS]
        self._block_xyz = d.qpos[self.block_qadr : self.block_qadr + 3]
        # qpos addresses of the observation's entries, for reads from one qpos.tolist()
        self._obs_qadr = (int(self.finger_qadr[0]), int(self.finger_qadr[1]), self.block_qadr)
        self._fixture_entries = itemgetter(*self._fixture_qadr.tolist())
        self._arm_q = d.qpos[self._arm_qslice]
        self._finger_q = d.qpos[self._finger_qslice]
        arm_fingers = np.concatenate([self.arm_qadr, self.finger_qadr])
        self._arm_finger_q = d.qpos[_contiguous(arm_fingers, "arm and finger qpos")]
        self._button_q = d.qpos[_contiguous(self.button_qadr, "button qpos")]
        self._button_entries = itemgetter(*self.button_qadr.tolist())
        self._half = np.full(3, 0.5)
        self._ctrl_targets = d.ctrl[self.ctrl_arm.start : self.ctrl_fingers.stop]
        self.reset_home()

    # ---------------------------------------------------------------- state
    def reset_home(self) -> None:
        """Reset to the ``home`` keyframe (arm home, block flat, fixtures at 0, lights off)."""
        mujoco.mj_resetDataKeyframe(self.model, self.data, self.home_key)
        self.data.userdata[:] = 0.0
        self.forward()

    def forward(self) -> None:
        """Recompute derived quantities (kinematics, contacts, sensors) after editing the state."""
        mujoco.mj_forward(self.model, self.data)
        self._sync_lights()
        self._warnings_seen = int(self.data.warning.number.sum())

    def get_state(self) -> np.ndarray:
        """The full physics state (``mjSTATE_INTEGRATION``, incl. light states) as a float64 vector."""
        out = np.empty(mujoco.mj_stateSize(self.model, _STATE_SPEC))
        mujoco.mj_getState(self.model, self.data, out, _STATE_SPEC)
        return out

    def set_state(self, state: np.ndarray) -> None:
        """Restore a vector from :meth:`get_state` exactly (and recompute derived quantities).

        Raises:
            ValueError: if ``state`` has the wrong size for this model.
        """
        state = np.asarray(state, dtype=np.float64)
        size = mujoco.mj_stateSize(self.model, _STATE_SPEC)
        if state.shape != (size,):
            raise ValueError(f"state: expected shape ({size},) (mjSTATE_INTEGRATION), got {state.shape}")
        mujoco.mj_setState(self.model, self.data, state, _STATE_SPEC)
        self.forward()

    @staticmethod
    def state_size(model: mujoco.MjModel) -> int:
        """Length of :meth:`get_state` vectors for ``model``."""
        return mujoco.mj_stateSize(model, _STATE_SPEC)

    # ---------------------------------------------------------------- stepping
    def step(self) -> None:
        """Advance one 30 Hz control step (16 physics steps), update lights and kinematics.

        MuJoCo's stage timers (``data.timer``) are off during the substeps unless :attr:`engine_timers` is
        True: bit-identical physics, about 6 % less of it (:mod:`.engine_timers`).
        """
        self._advance()
        self._update_buttons(*self._button_q.tolist())

    def step_and_observe(self) -> tuple[list[float], list[float], str]:
        """:meth:`step`, then :meth:`observation_lists` and :meth:`instability` of the new state.

        The same values as the three calls, with ``qpos`` read once for the buttons, the observation and
        the block check (the env's per-step path).
        """
        self._advance()
        q = self._qpos.tolist()
        self._update_buttons(*self._button_entries(q))
        agent, env = self._observation_lists(q)
        a = self.block_qadr
        return agent, env, self._instability(q[a], q[a + 1], q[a + 2])

    def _advance(self) -> None:
        """The substeps, then the kinematics and centre-of-mass quantities of the final positions."""
        m, d = self.model, self.data
        if self.engine_timers:
            _mj_step(m, d, self.n_substeps)
        else:
            _timers_enter()
            try:
                _mj_step(m, d, self.n_substeps)
            finally:
                _timers_exit()
        # positions changed in the last substep: refresh kinematics so observations match qpos exactly
        _mj_kinematics(m, d)
        _mj_com_pos(m, d)

    def _update_buttons(self, d0: float, d1: float, d2: float) -> None:
        """Latch and toggle the lights from the red, green and blue button depths."""
        up = layout.BUTTON_RELEASE_DEPTH
        if d0 < up and d1 < up and d2 < up:
            l0, l1, l2 = self._latches.tolist()
            if not (l0 or l1 or l2):
                return  # fast path: every button up and re-armed
        u = self._userdata
        for i, depth in enumerate((d0, d1, d2)):
            if u[3 + i] == 0.0:
                if depth > layout.BUTTON_PRESS_DEPTH:
                    u[3 + i] = 1.0
                    u[i] = 1.0 - u[i]
                    self._sync_light(i)
            elif depth < layout.BUTTON_RELEASE_DEPTH:
                u[3 + i] = 0.0

    def _sync_light(self, i: int) -> None:
        on = self._userdata[i] > 0.5
        mat = self.light_mats[i]
        self.model.mat_rgba[mat] = self._light_on_rgba[i] if on else self._light_off_rgba[i]
        self.model.mat_emission[mat] = _LIGHT_EMISSION_ON if on else 0.0

    def _sync_lights(self) -> None:
        for i in range(3):
            self._sync_light(i)

    def instability(self) -> str:
        """Why the simulation is not trustworthy now ('' if it is): NaN, MuJoCo warnings, block out of scene."""
        x, y, z = self._block_xyz.tolist()
        return self._instability(x, y, z)

    def _instability(self, x: float, y: float, z: float) -> str:
        """:meth:`instability` with the block position (x, y, z) already read."""
        warnings = sum(self._warning_number.tolist())
        if warnings != self._warnings_seen:
            self._warnings_seen = warnings
            names = [mujoco.mjtWarning(i).name for i, n in enumerate(self._warning_number) if n > 0]
            return f"MuJoCo warnings {names}"
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
            return "non-finite block position"
        (x0, x1), (y0, y1), (z0, z1) = _SCENE_BOUNDS
        if not (x0 <= x <= x1 and y0 <= y <= y1 and z0 <= z <= z1):
            return f"block left the scene at ({x:.3f}, {y:.3f}, {z:.3f})"
        if z < _SANK_Z and not self._block_over_drawer(x, y):
            return f"block sank below the desk top at ({x:.3f}, {y:.3f}, {z:.3f})"
        return ""

    @staticmethod
    def _block_over_drawer(x: float, y: float) -> bool:
        x0, x1 = layout.DRAWER_INNER_X
        return x0 - 0.03 <= x <= x1 + 0.03 and y <= layout.DESK_Y[0] + 0.17

    # ---------------------------------------------------------------- observation
    def read_observation(self, agent_pos: np.ndarray, environment_state: np.ndarray) -> None:
        """Fill ``agent_pos`` (8,) and ``environment_state`` (11,) in place (any float dtype)."""
        agent_pos[:], environment_state[:] = self.observation_lists()

    def observation_lists(self) -> tuple[list[float], list[float]]:
        """The 8-D ``agent_pos`` and 11-D ``environment_state`` as Python floats (the per-step read)."""
        return self._observation_lists(self._qpos.tolist())

    def _observation_lists(self, q: list[float]) -> tuple[list[float], list[float]]:
        """:meth:`observation_lists` from ``q``, all of ``qpos`` as floats."""
        r = self._ee_xmat.tolist()  # row-major world-from-EE
        # relative to home: R_rel = R_ee @ diag(1, -1, -1) (negate columns 1 and 2)
        rel = (r[0], -r[1], -r[2], r[3], -r[4], -r[5], r[6], -r[7], -r[8])
        f0, f1, a = self._obs_qadr
        agent = self._ee_xpos.tolist()
        agent += _ee_euler_from_rowmajor(rel)  # the EE convention (state.ee_euler_to_matrix)
        agent += (q[f0], q[f1])
        env = q[a : a + 3]
        env += _quat_to_block_euler(q[a + 3 : a + 7])
        env += self._fixture_entries(q)
        return agent, env

    def observation_vector(self) -> np.ndarray:
        """The 19-D state vector (robot 8 + environment 11), float64."""
        out = np.empty(FULL_STATE_DIM)
        self.read_observation(out[:STATE_DIM], out[STATE_DIM:])
        return out

    def snapshot(self) -> SceneState:
        """A :class:`SceneState` of now, including the light states."""
        return SceneState.from_vector(self.observation_vector(), lights=self.lights())

    # ---------------------------------------------------------------- named accessors
    def ee_pos(self) -> np.ndarray:
        """End-effector (grasp point between the fingers) position, world frame (view)."""
        return self._site_xpos[self.ee_site]

    def ee_xmat(self) -> np.ndarray:
        """End-effector rotation, row-major 9-vector (view)."""
        return self._site_xmat[self.ee_site]

    def ee_jacobian(self, jacp: np.ndarray, jacr: np.ndarray) -> None:
        """Fill the (3, nv) translational and rotational Jacobians of the end-effector site."""
        mujoco.mj_jacSite(self.model, self.data, jacp, jacr, self.ee_site)

    def arm_qpos(self) -> np.ndarray:
        """The 7 arm joint angles (copy)."""
        return self._qpos[self.arm_qadr]

    def finger_qpos(self) -> np.ndarray:
        """Left and right finger openings (copy)."""
        return self._qpos[self.finger_qadr]

    def arm_qpos_view(self) -> np.ndarray:
        """The 7 arm joint angles as a live view into ``qpos`` (do not write)."""
        return self._arm_q

    def finger_qpos_view(self) -> np.ndarray:
        """The 2 finger openings as a live view into ``qpos`` (do not write)."""
        return self._finger_q

    def arm_finger_qpos_view(self) -> np.ndarray:
        """The 7 arm joint angles then the 2 finger openings as a live view into ``qpos`` (do not write)."""
        return self._arm_finger_q

    def set_arm(self, arm_qpos: np.ndarray, fingers: np.ndarray) -> None:
        """Place the arm (7 joints) and fingers (2 openings) at rest, with matching actuator targets."""
        d = self.data
        d.qpos[self.arm_qadr] = arm_qpos
        d.qpos[self.finger_qadr] = fingers
        d.qvel[self.arm_dofadr] = 0.0
        d.ctrl[self.ctrl_arm] = arm_qpos
        d.ctrl[self.ctrl_fingers] = fingers

    def set_arm_ctrl(self, arm_targets: np.ndarray, finger_targets: np.ndarray) -> None:
        """Set the position-actuator targets of the 7 arm joints and 2 fingers."""
        self._ctrl[self.ctrl_arm] = arm_targets
        self._ctrl[self.ctrl_fingers] = finger_targets

    def ctrl_targets_view(self) -> np.ndarray:
        """The 7 arm then the 2 finger actuator targets as a live view into ``ctrl``."""
        return self._ctrl_targets

    def set_ctrl_targets(self, targets: list[float]) -> None:
        """Set the 7 arm and 2 finger actuator targets from one sequence of 9 (arm first)."""
        self._ctrl_targets[:] = targets

    def block_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Block centre position and (w, x, y, z) quaternion (copies)."""
        a = self.block_qadr
        return self._qpos[a : a + 3].copy(), self._qpos[a + 3 : a + 7].copy()

    def set_block_pose(self, pos: ArrayLike, quat: ArrayLike) -> None:
        """Place the block at rest at ``pos`` with orientation ``quat`` (w, x, y, z; normalised here)."""
        quat = np.asarray(quat, dtype=np.float64)
        a, v = self.block_qadr, self.block_dofadr
        self.data.qpos[a : a + 3] = pos
        self.data.qpos[a + 3 : a + 7] = quat / np.linalg.norm(quat)
        self.data.qvel[v : v + 6] = 0.0

    def door_position(self) -> float:
        """Sliding-door position (m, 0 = fully left)."""
        return float(self._qpos[self.door_qadr])

    def drawer_position(self) -> float:
        """Drawer opening (m, 0 = closed)."""
        return float(self._qpos[self.drawer_qadr])

    def set_fixtures(self, door: float, drawer: float) -> None:
        """Set the door and drawer joint positions (at rest), clipped to their ranges."""
        self.data.qpos[self.door_qadr] = min(max(door, 0.0), layout.DOOR_TRAVEL)
        self.data.qpos[self.drawer_qadr] = min(max(drawer, 0.0), layout.DRAWER_TRAVEL)
        self.data.qvel[self.door_dofadr] = 0.0
        self.data.qvel[self.drawer_dofadr] = 0.0

    def button_displacements(self) -> np.ndarray:
        """Red, green, blue button displacements (m, 0 = up) (copy)."""
        return self._qpos[self.button_qadr]

    def lights(self) -> tuple[bool, bool, bool]:
        """Red, green, blue light states."""
        u = self._userdata
        return bool(u[0] > 0.5), bool(u[1] > 0.5), bool(u[2] > 0.5)

    def lights_array(self) -> np.ndarray:
        """Red, green, blue light states as a new bool array."""
        return _greater(self._lights_u, self._half)  # lights > 0.5, without converting the scalar

    def set_lights(self, lights: tuple[bool, bool, bool] | np.ndarray) -> None:
        """Switch the three lights (red, green, blue) on/off (does not press any button)."""
        self.data.userdata[_LIGHTS] = np.asarray(lights, dtype=np.float64)
        self.data.userdata[_LATCHES] = 0.0
        self._sync_lights()

    def zero_velocities(self) -> None:
        """Stop every body (used after editing a pose)."""
        self.data.qvel[:] = 0.0
        self.data.qacc_warmstart[:] = 0.0

    def settle(self, n_control_steps: int) -> None:
        """Let the scene come to rest for some control steps with the current actuator targets."""
        for _ in range(n_control_steps):
            self.step()


def _contiguous(addresses: np.ndarray, what: str) -> slice:
    """The slice covering consecutive ``addresses`` (the model is authored so that they are)."""
    start = int(addresses[0])
    if not np.array_equal(addresses, np.arange(start, start + len(addresses))):
        raise ValueError(f"{what}: expected consecutive addresses in the model, got {addresses.tolist()}")
    return slice(start, start + len(addresses))


def _quat_to_block_euler(q: list[float]) -> tuple[float, float, float]:
    """The block's Euler angles of its unit quaternion ``q`` (w, x, y, z): ``_block_euler_from_rowmajor``
    of the rotation matrix, with only the matrix entries it reads computed, each by the same operations as in
    the full matrix (so the same floats; ``tests/envs/test_playroom_physics.py``)."""
    w, x, y, z = q
    sp = -(2 * (x * z - w * y))  # -R[2, 0]
    sp = 1.0 if sp > 1.0 else (-1.0 if sp < -1.0 else sp)
    pitch = math.asin(sp)
    if abs(sp) > _GIMBAL_LOCK_SIN:  # roll = 0, yaw from R[0, 1] and R[1, 1]
        return 0.0, pitch, math.atan2(-(2 * (x * y - w * z)), 1 - 2 * (x * x + z * z))
    # roll from R[2, 1] and R[2, 2], yaw from R[1, 0] and R[0, 0]
    roll = math.atan2(2 * (y * z + w * x), 1 - 2 * (x * x + y * y))
    return roll, pitch, math.atan2(2 * (x * y + w * z), 1 - 2 * (y * y + z * z))


__all__ = ["CAMERAS", "SCENE_XML", "PhysicsUnstableError", "PlayroomPhysics"]
