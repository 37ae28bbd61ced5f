"""8-D delta actions -> actuator targets: a Cartesian target integrated from the deltas, then one step of
damped-least-squares differential IK (``mj_jacSite``) with a null-space pull towards the home posture.

Per control step (30 Hz):

1. Clip the action to ``ACTION_LOW``/``ACTION_HIGH`` (finite actions only; the env rejects NaN/inf).
2. Target position += action[0:3], clipped to the workspace box (``layout.WORKSPACE_LOW/HIGH``) and kept
   within ``MAX_POS_LEAD`` of the actual end-effector per axis, so a blocked arm does not wind up.
3. Target orientation = exp(action[3:6]) * target (world-frame axis-angle increment), kept within
   ``MAX_ROT_LEAD`` of the actual orientation.
4. dq = J^T (J J^T + lambda^2 I)^-1 e + (I - J# J) k_null (q_home - q), e = [pos error; rot error];
   the arm's position actuators get q + dq (at most ``MAX_JOINT_STEP`` per joint, inside the joint ranges).
   A joint that q + dq would take past its range stops at it and the others are solved again without it
   (``_resolve_at_limits``, controller v2): steps that clip no joint are unchanged.
5. Finger targets += action[6:8], clipped to the finger range and kept within ``MAX_FINGER_LEAD`` of the
   actual opening (this bounds the grip force and keeps release immediate).
"""

from __future__ import annotations

import ctypes
import math
from operator import add as _add
from operator import gt as _gt
from operator import lt as _lt

import mujoco
import numpy as np

from lerobot_play.datasets.features import ACTION_HIGH, ACTION_LOW
from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.libmujoco import bind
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

# the per-step calls that take varying arguments (those on fixed buffers are bound per controller)
_isfinite, _sqrt = math.isfinite, math.sqrt
_matmul, _multiply = np.matmul, np.multiply


class DeltaEEController:
    """Integrates delta actions into a Cartesian target and maps it to joint targets.

    Written for speed (it runs every control step): the per-joint and per-axis arithmetic on Python
    floats, numpy only for the three products with the Jacobian (numpy's BLAS calls: another kernel would
    change the bits), MuJoCo's C routines for the quaternion maths, the Jacobian and the 6x6 Cholesky solve
    called through ctypes on buffers fixed once (:func:`.libmujoco.bind`), and no per-step numpy allocation.

    Args:
        physics: the scene to control.
    """

    def __init__(self, physics: PlayroomPhysics):
        self.physics = physics
        nv = physics.model.nv
        self._jac = np.zeros((6, nv))
        self._jacp, self._jacr = self._jac[0:3], self._jac[3:6]  # contiguous row blocks for mj_jacSite
        arm = physics.arm_dof_slice
        self._j = self._jac[:, arm]  # (6, 7) view
        self._jt = self._j.T
        self._lam2_eye = (DLS_DAMPING**2) * np.eye(6)
        self._a = np.zeros((6, 6))
        self._qlo = physics.arm_range[:, 0] + JOINT_LIMIT_MARGIN
        self._qhi = physics.arm_range[:, 1] - JOINT_LIMIT_MARGIN
        self._q_home_scaled = NULL_SPACE_GAIN * layout.HOME_ARM_QPOS
        self._limits = tuple(zip(self._qlo.tolist(), self._qhi.tolist(), strict=True))
        self._qlo_list, self._qhi_list = self._qlo.tolist(), self._qhi.tolist()
        self._home_scaled = self._q_home_scaled.tolist()
        self._err = np.zeros(6)
        self._err_pos, self._err_rot = self._err[0:3], self._err[3:6]  # mju_rotVecQuat fills err_rot
        self._rhs = np.zeros(6)
        self._y = np.zeros(6)
        self._z = np.zeros(7)
        self._dq = np.zeros(7)
        # buffers of the re-solve at the joint limits
        self._jf = np.zeros((6, 7))
        self._jft = self._jf.T
        self._jv = np.zeros(6)
        self._free_mask = np.zeros(7)
        self._dq_fixed = np.zeros(7)
        self._zf = np.zeros(7)
        self._quat = np.zeros(4)
        self._dquat = np.zeros(4)
        self._rot = np.zeros(3)
        self._axis = np.zeros(3)
        self._ws = tuple(zip(layout.WORKSPACE_LOW.tolist(), layout.WORKSPACE_HIGH.tolist(), strict=True))
        self._act = tuple(
            zip(ACTION_LOW.astype(np.float64).tolist(), ACTION_HIGH.astype(np.float64).tolist(), strict=True)
        )
        # live views into mjData (stable for the lifetime of physics.data)
        self._ee_pos, self._ee_xmat = physics.ee_pos(), physics.ee_xmat()
        self._arm_finger_q = physics.arm_finger_qpos_view()
        self._ctrl_targets = physics.ctrl_targets_view()
        self._targets = np.zeros(5)  # position target (3) and finger targets (2), read and written at once
        self.target_pos = self._targets[0:3]
        self._target_quat = np.zeros(4)
        self.finger_target = self._targets[3:5]
        self._bind_routines()
        self.reset()

    @property
    def target_quat(self) -> np.ndarray:
        """The orientation target (w, x, y, z), a buffer the controller updates in place."""
        return self._target_quat

    @target_quat.setter
    def target_quat(self, value: np.ndarray) -> None:
        self._target_quat[:] = value  # the per-step routines are bound to this buffer

    def _bind_routines(self) -> None:
        """The per-step MuJoCo routines with their buffers fixed (:func:`.libmujoco.bind`: ctypes calls of
        the same C functions on the same memory, the same bits as the bindings' calls)."""
        p, quat, tq, rot, a6, y, rhs, err = (
            self.physics,
            self._quat,
            self._target_quat,
            self._rot,
            self._a,
            self._y,
            self._rhs,
            self._err,
        )
        a6_flat, lam_flat = a6.reshape(36), self._lam2_eye.reshape(36)  # views
        self._c_mat2quat = bind("mju_mat2Quat", quat, self._ee_xmat)
        self._angle = ctypes.c_double()  # the rotation increment's angle, set before each call
        self._c_axis_angle = bind("mju_axisAngle2Quat", self._dquat, self._axis, self._angle)
        self._c_mul_quat = bind("mju_mulQuat", tq, self._dquat, tq)
        self._c_sub_quat = bind("mju_subQuat", rot, tq, quat)
        self._c_rot_err = bind("mju_rotVecQuat", self._err_rot, rot, quat)
        self._c_jacobian = bind("mj_jacSite", p.model, p.data, self._jacp, self._jacr, p.ee_site)
        self._c_rhs = bind("mju_sub", rhs, err, rhs, c_args=(rhs, err, rhs, 6))  # rhs = e - (J z)
        self._c_damp = bind("mju_addTo", a6_flat, lam_flat, c_args=(a6_flat, lam_flat, 36))  # A += lambda^2 I
        self._c_chol_factor = bind("mju_cholFactor", a6, 0.0, c_args=(a6, 6, 0.0))
        self._c_chol_solve = bind("mju_cholSolve", y, a6, rhs, c_args=(y, a6, rhs, 6))
        jv = self._jv
        self._c_rhs_fixed = bind("mju_sub", rhs, err, jv, c_args=(rhs, err, jv, 6))  # rhs = e - (J dq_fixed)
        self._c_rhs_free = bind("mju_sub", rhs, rhs, jv, c_args=(rhs, rhs, jv, 6))  # rhs -= (Jf zf)

    def reset(self) -> None:
        """Set the targets to the current end-effector pose and finger openings."""
        p = self.physics
        self.target_pos[:] = p.ee_pos()
        mujoco.mju_mat2Quat(self.target_quat, p.ee_xmat())
        self.finger_target[:] = p.finger_qpos()

    def apply(self, action: np.ndarray) -> None:
        """Turn one 8-D action into actuator targets; out-of-bound values are clipped.

        Raises:
            ValueError: if an entry is NaN or infinite (nothing is changed then).
        """
        a = action.tolist() if isinstance(action, np.ndarray) else [float(v) for v in action]
        # a finite sum has only finite terms; a non-finite one (NaN, inf, or finite terms that overflow) is
        # checked term by term
        if not _isfinite(sum(a)) and not all(map(_isfinite, a)):
            raise ValueError(f"action: expected finite values, got {a}")
        # clamp(v) = min(max(v, low), high), written out: Python 3.12's min/max cost ~10x a comparison
        a = [
            low if v < low else (high if v > high else v) for v, (low, high) in zip(a, self._act, strict=True)
        ]
        q, t = self._arm_finger_q.tolist(), self._targets.tolist()  # t: position target (3), fingers (2)
        # position target: integrate, clip to the workspace box, leash to the actual end-effector; fills
        # err[0:3] (each clamp is min(max(v, lo), hi) for lo <= hi, bit for bit)
        err = []
        for i, e, (lo, hi) in zip((0, 1, 2), self._ee_pos.tolist(), self._ws, strict=True):
            v = t[i] + a[i]
            v = lo if v < lo else (hi if v > hi else v)
            lo, hi = e - MAX_POS_LEAD, e + MAX_POS_LEAD
            v = lo if v < lo else (hi if v > hi else v)
            t[i] = v
            err.append(v - e)
        self._err_pos[:] = err
        self._update_orientation_target(a)
        arm = self._solve_ik(q[0:7])
        # finger targets: integrate, leash to the actual opening, clip to the finger range (clamps as above)
        f_lo, f_hi = layout.FINGER_RANGE
        for i, actual in ((3, q[7]), (4, q[8])):
            v, lo, hi = t[i] + a[i + 3], actual - MAX_FINGER_LEAD, actual + MAX_FINGER_LEAD
            v = lo if v < lo else (hi if v > hi else v)
            t[i] = f_lo if v < f_lo else (f_hi if v > f_hi else v)
        self._targets[:] = t
        self._ctrl_targets[:] = arm + t[3:5]  # the 7 arm then the 2 finger actuators

    def _update_orientation_target(self, a: list[float]) -> None:
        """Target = exp(w) * target (world-frame increment), leashed to the actual orientation; fills err[3:6]."""
        rot = self._rot
        self._c_mat2quat()  # quat = the current orientation
        wx, wy, wz = a[3], a[4], a[5]
        angle = _sqrt(wx * wx + wy * wy + wz * wz)
        if angle > 1e-12:
            self._axis[:] = (wx / angle, wy / angle, wz / angle)
            self._angle.value = angle
            self._c_axis_angle()  # dquat = the increment
            self._c_mul_quat()  # target = dquat * target, in place: MuJoCo multiplies into a temporary
        self._c_sub_quat()  # rot = target vs. current, in the end-effector frame
        rx, ry, rz = rot.tolist()
        rot_err = _sqrt(rx * rx + ry * ry + rz * rz)
        if rot_err > MAX_ROT_LEAD:
            rot *= MAX_ROT_LEAD / rot_err
            tq = self._target_quat
            tq[:] = self._quat
            mujoco.mju_quatIntegrate(tq, rot, 1.0)
        self._c_rot_err()  # err[3:6] = rot in the world frame

    def _solve_ik(self, q: list[float]) -> list[float]:
        """Joint targets q + dq, dq = z + J^T (J J^T + lambda^2 I)^-1 (e - J z), z = k (q_home - q).

        The element-wise steps run on Python floats: each is the one IEEE operation numpy did (an add, a
        multiply or a clamp), so the targets are bit for bit those of the numpy form (recordings unchanged).
        """
        self._c_jacobian()
        j, jt, z, rhs, y, dq = self._j, self._jt, self._z, self._rhs, self._y, self._dq
        zl = [qi * -NULL_SPACE_GAIN + hi for qi, hi in zip(q, self._home_scaled, strict=True)]
        z[:] = zl
        _matmul(j, z, out=rhs)
        self._c_rhs()  # rhs = e - rhs (numpy's subtract, element for element)
        _matmul(j, jt, out=self._a)
        self._c_damp()  # a += lambda^2 I (numpy's add, element for element)
        self._c_chol_factor()
        self._c_chol_solve()  # y = a^-1 rhs
        _matmul(jt, y, out=dq)
        # limited per step (clip = max(min(x, hi), lo) for lo < hi) and kept inside the joint ranges
        m, nm = MAX_JOINT_STEP, -MAX_JOINT_STEP
        step = [nm if d < nm else (m if d > m else d) for d in map(_add, dq.tolist(), zl)]
        qt = list(map(_add, q, step))
        if not (any(map(_gt, qt, self._qhi_list)) or any(map(_lt, qt, self._qlo_list))):
            return qt  # inside the ranges: clipping to them would change nothing
        qt = []
        for qi, d, (lo, hi) in zip(q, self._resolve_at_limits(q, step, zl), self._limits, strict=True):
            t = qi + (nm if d < nm else (m if d > m else d))
            qt.append(lo if t < lo else (hi if t > hi else t))
        return qt

    def _resolve_at_limits(self, q: list[float], dq: list[float], z: list[float]) -> list[float]:
        """Joints that the solution drives past their range stop at it; the others take over their share.

        Clipping those joints alone would leave part of the error uncorrected along a direction the IK
        never sees. Wrist bent to its stop with an orientation target beyond it, the hand then drifted
        with its leashed position target (after a failed stand-up in a 32-minute operator trace: 1.16 m
        above the desk, docs/playroom.md). Here the clamped joints' step is fixed at their limit, their
        columns leave J and the rest is solved again (up to 7 rounds, one per joint). Takes the clipped
        step ``dq`` and returns the new one; steps that clip nothing never come here.

        Per round, in numpy terms (and bit for bit: the element-wise steps on floats, the products with
        J on the same BLAS calls and operands as that form): ``qt = q + clip(dq)``, ``newly = free &
        (qt outside the range)``, ``free &= ~newly``, ``dq_fixed = where(free, 0, where(newly,
        clip(qt, lo, hi) - q, dq))``, ``jf = j * free``, ``zf = z * free``, ``rhs = e - j @ dq_fixed -
        jf @ zf``, ``y = (jf @ jf.T + lambda^2 I)^-1 rhs``, ``dq = where(free, jf.T @ y + zf, dq_fixed)``.
        """
        j, jf, jft, y, jv = self._j, self._jf, self._jft, self._y, self._jv
        m, nm, limits = MAX_JOINT_STEP, -MAX_JOINT_STEP, self._limits
        free = [True] * 7
        for _ in range(7):
            qt = [qi + (nm if d < nm else (m if d > m else d)) for qi, d in zip(q, dq, strict=True)]
            newly = [f and (t > hi or t < lo) for f, t, (lo, hi) in zip(free, qt, limits, strict=True)]
            if not any(newly):
                return dq
            free = [f and not n for f, n in zip(free, newly, strict=True)]
            fixed = [  # dq_fixed
                0.0 if f else ((lo if t < lo else (hi if t > hi else t)) - qi if n else d)
                for f, n, qi, d, t, (lo, hi) in zip(free, newly, q, dq, qt, limits, strict=True)
            ]
            mask = [1.0 if f else 0.0 for f in free]
            zf = [zi * w for zi, w in zip(z, mask, strict=True)]
            self._free_mask[:] = mask
            self._dq_fixed[:] = fixed
            self._zf[:] = zf
            _multiply(j, self._free_mask, out=jf)
            _matmul(j, self._dq_fixed, out=jv)
            self._c_rhs_fixed()  # rhs = e - jv
            _matmul(jf, self._zf, out=jv)
            self._c_rhs_free()  # rhs -= jv
            _matmul(jf, jft, out=self._a)
            self._c_damp()
            self._c_chol_factor()
            self._c_chol_solve()
            _matmul(jft, y, out=self._dq)
            solved = self._dq.tolist()
            dq = [s + w if f else d for s, w, f, d in zip(solved, zf, free, fixed, strict=True)]
        return dq
