"""8-D delta actions -> actuator targets: a Cartesian target integrated from the deltas, then one step of
damped-least-squares differential IK (``mj_jacSite``) with a null-space pull towards the home posture.

Per control step (30 Hz):

1. Clip the action to ``ACTION_LOW``/``ACTION_HIGH`` (finite actions only; the env rejects NaN/inf).
2. Target position += action[0:3], clipped to the workspace box (``layout.WORKSPACE_LOW/HIGH``) and kept
   within ``MAX_POS_LEAD`` of the actual end-effector per axis, so a blocked arm does not wind up.
3. Target orientation = exp(action[3:6]) * target (world-frame axis-angle increment), kept within
   ``MAX_ROT_LEAD`` of the actual orientation.
4. dq = J^T (J J^T + lambda^2 I)^-1 e + (I - J# J) k_null (q_home - q), e = [pos error; rot error];
   the arm's position actuators get q + dq (clipped to the joint ranges).
5. Finger targets += action[6:8], clipped to the finger range and kept within ``MAX_FINGER_LEAD`` of the
   actual opening (this bounds the grip force and keeps release immediate).
"""

from __future__ import annotations

import mujoco
import numpy as np

from lerobot_play.datasets.features import ACTION_HIGH, ACTION_LOW
from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.physics import PlayroomPhysics

DLS_DAMPING = 0.05
"""Damping lambda of the least-squares IK (m-equivalent); larger = smoother near singularities."""
NULL_SPACE_GAIN = 0.05
"""Fraction of the posture error (q_home - q) corrected per control step in the null space."""
MAX_POS_LEAD = 0.05
"""How far the Cartesian target may lead the actual end-effector, per axis (m)."""
MAX_ROT_LEAD = 0.35
"""How far the orientation target may lead the actual orientation (rad)."""
MAX_FINGER_LEAD = 0.012
"""How far a finger target may lead the actual finger opening (m); bounds the grip force (~7 N)."""
MAX_JOINT_STEP = 0.25
"""Largest joint-target change from the current joint angle per control step (rad)."""
JOINT_LIMIT_MARGIN = 0.01
"""Joint targets stay this far inside the joint ranges (rad)."""


class DeltaEEController:
    """Integrates delta actions into a Cartesian target and maps it to joint targets.

    Args:
        physics: the scene to control.
    """

    def __init__(self, physics: PlayroomPhysics):
        self.physics = physics
        nv = physics.model.nv
        self._jacp = np.zeros((3, nv))
        self._jacr = np.zeros((3, nv))
        self._dof = physics.arm_dofadr
        self._lam2_eye = (DLS_DAMPING**2) * np.eye(6)
        self._eye7 = np.eye(7)
        self._qlo = physics.arm_range[:, 0] + JOINT_LIMIT_MARGIN
        self._qhi = physics.arm_range[:, 1] - JOINT_LIMIT_MARGIN
        self._err = np.zeros(6)
        self._quat = np.zeros(4)
        self._dquat = np.zeros(4)
        self._tmp_quat = np.zeros(4)
        self.target_pos = np.zeros(3)
        self.target_quat = np.zeros(4)
        self.finger_target = np.zeros(2)
        self._action = np.zeros(8)
        self.reset()

    def reset(self) -> None:
        """Set the targets to the current end-effector pose and finger openings."""
        p = self.physics
        self.target_pos[:] = p.ee_pos()
        mujoco.mju_mat2Quat(self.target_quat, p.ee_xmat())
        self.finger_target[:] = p.finger_qpos()

    def apply(self, action: np.ndarray) -> None:
        """Turn one (finite) 8-D action into actuator targets; out-of-bound values are clipped."""
        a = np.clip(action, ACTION_LOW, ACTION_HIGH, out=self._action)
        p = self.physics
        ee = p.ee_pos()
        # 1. position target: integrate, clip to workspace, leash to the actual EE
        t = self.target_pos
        t += a[0:3]
        np.clip(t, layout.WORKSPACE_LOW, layout.WORKSPACE_HIGH, out=t)
        np.clip(t, ee - MAX_POS_LEAD, ee + MAX_POS_LEAD, out=t)
        # 2. orientation target: world-frame increment, leashed to the actual orientation
        mujoco.mju_mat2Quat(self._quat, p.ee_xmat())
        _quat_from_rotvec(self._dquat, a[3:6])
        mujoco.mju_mulQuat(self._tmp_quat, self._dquat, self.target_quat)
        self.target_quat[:] = self._tmp_quat
        err = self._err
        mujoco.mju_subQuat(err[3:6], self.target_quat, self._quat)  # body-frame error of target vs current
        angle = float(np.sqrt(err[3] * err[3] + err[4] * err[4] + err[5] * err[5]))
        if angle > MAX_ROT_LEAD:
            err[3:6] *= MAX_ROT_LEAD / angle
            mujoco.mju_copy(self.target_quat, self._quat)
            mujoco.mju_quatIntegrate(self.target_quat, err[3:6], 1.0)
        # body-frame rotation error -> world frame
        r = p.ee_xmat().reshape(3, 3)
        err[3:6] = r @ err[3:6]
        err[0:3] = t - ee
        # 3. damped least squares + null-space posture term
        p.ee_jacobian(self._jacp, self._jacr)
        jac = np.concatenate((self._jacp[:, self._dof], self._jacr[:, self._dof]))
        jac_pinv = jac.T @ np.linalg.inv(jac @ jac.T + self._lam2_eye)
        q = p.arm_qpos()
        dq = jac_pinv @ err + (self._eye7 - jac_pinv @ jac) @ (NULL_SPACE_GAIN * (layout.HOME_ARM_QPOS - q))
        np.clip(dq, -MAX_JOINT_STEP, MAX_JOINT_STEP, out=dq)
        q += dq
        np.clip(q, self._qlo, self._qhi, out=q)
        # 4. fingers
        f = self.finger_target
        f += a[6:8]
        fq = p.finger_qpos()
        np.clip(f, fq - MAX_FINGER_LEAD, fq + MAX_FINGER_LEAD, out=f)
        np.clip(f, layout.FINGER_RANGE[0], layout.FINGER_RANGE[1], out=f)
        p.set_arm_ctrl(q, f)


def _quat_from_rotvec(out: np.ndarray, rotvec: np.ndarray) -> None:
    """Unit quaternion (w, x, y, z) of a rotation vector (axis * angle, rad)."""
    angle = float(np.sqrt(rotvec[0] * rotvec[0] + rotvec[1] * rotvec[1] + rotvec[2] * rotvec[2]))
    if angle < 1e-12:
        out[0], out[1], out[2], out[3] = 1.0, 0.0, 0.0, 0.0
        return
    s = np.sin(0.5 * angle) / angle
    out[0] = np.cos(0.5 * angle)
    out[1], out[2], out[3] = rotvec[0] * s, rotvec[1] * s, rotvec[2] * s
