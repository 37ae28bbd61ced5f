"""Smooth waypoint following through the Playroom's 8-D delta action interface.

:class:`Mover` keeps an exact mirror of the env controller's targets (the controller integrates the
position deltas, clips the target to the workspace box and leashes it to the actual end effector, see
``envs/playroom/controller.py``) and offers motion primitives as *generators* that yield one 8-D action
per 30 Hz control step:

- :meth:`Mover.move_to`: a trapezoidal speed profile (bounded acceleration, smooth stop: the speed never
  exceeds ``sqrt(2 a d)`` at distance ``d``) towards a waypoint, with an optional gripper yaw and finger
  goal, an optional stop condition, and stall detection when contact blocks the hand;
- :meth:`Mover.hold`: stay (optionally pressing towards a point);
- :meth:`Mover.fingers`: drive both fingers to an opening at a rate, then settle.

Every action is clipped to ``features.ACTION_LOW/HIGH``: exactly what a policy can output. Optional
Ornstein-Uhlenbeck tremor (``tremor`` > 0) makes the motion human-like for the play operator.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom import controller, layout
from lerobot_play.envs.playroom.state import ee_euler_to_matrix

DT = 1.0 / F.FPS
"""Control period (s)."""
DEFAULT_SPEED = 0.35
"""Default peak end-effector speed (m/s); the action bound allows 0.6 m/s."""
DEFAULT_ACCEL = 1.5
"""Default end-effector acceleration and deceleration (m/s^2)."""
ARRIVE_TOL = 0.01
"""End-effector distance to a waypoint that counts as arrived (m)."""
YAW_TOL = 0.04
"""Yaw error that counts as arrived (rad)."""
YAW_RATE = 2.0
"""Default gripper yaw rate (rad/s)."""
FINGER_RATE = 0.12
"""Default finger speed (m/s per finger); the action bound allows 0.15 m/s."""
STALL_STEPS = 10
"""A move whose end effector advanced less than ``STALL_DIST`` in this many steps is blocked (steps)."""
STALL_DIST = 0.005
"""See ``STALL_STEPS`` (m)."""
COMMANDED_TREMORS = 4.0
"""A move's target counts as at its goal within ``1e-4`` m plus this many tremor stds (the tremor moves the
target by about one std every step, so without the allowance a blocked move with tremor never stalls out and
waits for its ``max_steps``)."""
YAW_STALL = 0.01
"""A yaw error that shrank less than this in ``STALL_STEPS`` steps no longer improves (rad)."""
LEVEL_RATE = 0.9
"""Rate at which the orientation target is turned back to "pointing straight down" (rad/s): the hand
starts (or gets knocked) slightly tilted, and a tilted hand wedges on the block when pushing."""
TREMOR_TAU_S = 0.25
"""Correlation time of the optional tremor (s)."""

_clip = np._core.umath.clip  # type: ignore[attr-defined]  # numpy's stubs leave out the private np._core
"""The ufunc ``np.clip`` ends in, without its Python wrappers (~10 us a call): the same results."""
_EYE3 = np.eye(3)
_EYE3.flags.writeable = False
_WS_LO, _WS_HI = layout.WORKSPACE_LOW.tolist(), layout.WORKSPACE_HIGH.tolist()
_TREMOR_DECAY = 1.0 - DT / TREMOR_TAU_S
_TREMOR_SCALE = np.sqrt(2.0 * (DT / TREMOR_TAU_S))

Action = np.ndarray
Motion = Generator[Action, None, bool]
"""A motion primitive: yields actions, returns whether it reached its goal."""


def wrap_angle(a: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return float((a + np.pi) % (2.0 * np.pi) - np.pi)


class Mover:
    """Mirror of the controller's targets plus smooth motion primitives.

    Args:
        rng: random generator for the optional tremor.
        tremor: stationary standard deviation of the positional tremor (m per step); 0 = none.
    """

    def __init__(self, rng: np.random.Generator | None = None, tremor: float = 0.0):
        if tremor < 0.0 or not np.isfinite(tremor):
            raise ValueError(f"tremor: expected a finite value >= 0 (m per step), got {tremor!r}")
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.tremor = float(tremor)
        self._noise = np.zeros(3)
        self.target = np.zeros(3)
        self.yaw = 0.0
        self.rot_target = np.eye(3)  # mirror of the controller's orientation target (relative to home)
        self.rot_now = np.eye(3)
        self.finger_target = np.zeros(2)
        self.ee = np.zeros(3)
        self.ee_yaw = 0.0
        self.fingers_now = np.zeros(2)
        self.levelling = True  # turn the orientation target back to "pointing down"; off to keep a tilt
        self._last_mirror: tuple | None = None  # (action returned, state before, state after): see follow()
        self._last_level: tuple | None = None  # (rot_target, its levelling increment): see _level_values()

    # ------------------------------------------------------------------ state
    def sync(self, agent_pos: np.ndarray, reset: bool = False) -> None:
        """Read the robot state (8,) of the new step; on ``reset`` the targets restart at the actual pose."""
        self.ee = np.asarray(agent_pos[0:3], dtype=np.float64)
        self.fingers_now = np.asarray(agent_pos[6:8], dtype=np.float64)
        self.rot_now = _ee_rotation(agent_pos[3:6])
        # the heading of the hand's x axis, as target_heading() measures the target's; not agent_pos[5], the
        # observation's yaw, which is the heading of the closing axis (they differ while the hand is tilted)
        self.ee_yaw = _heading(self.rot_now)
        if reset:
            self.target = self.ee.copy()
            self.yaw = self.ee_yaw
            self.rot_target = self.rot_now.copy()
            self.finger_target = self.fingers_now.copy()
            self._noise[:] = 0.0

    def take_over(self, other: Mover) -> None:
        """Continue from ``other``'s mirror (its targets and tremor state): a hand-over between movers
        driving the same controller stays exact."""
        self.target, self.yaw = other.target.copy(), other.yaw
        self.rot_target, self.finger_target = other.rot_target.copy(), other.finger_target.copy()
        self._noise = other._noise.copy()

    def target_heading(self) -> float:
        """Heading of the orientation target (rad, from home): the yaw that levelling keeps."""
        return _heading(self.rot_target)

    def resync_yaw(self) -> float:
        """Set the yaw the turns plan from (:attr:`yaw`, an integral of the commanded turns) to the heading of
        the orientation target, and return how far it was off (rad).

        The two part when the controller leashes the target to a hand that a contact holds back (turning
        a block that resists) and when a tilt (:meth:`emit` with ``d_rot``) replaces the yaw command; the
        integral then keeps the offset, and every later turn stops that far from its goal. In 32 minutes
        of scripted play (operator v4) the offset reached 0.6 rad, and grasps came down that far off the
        block's faces. The controller itself only ever sees increments, so this changes no target.
        """
        heading = self.target_heading()
        off = wrap_angle(self.yaw - heading)
        self.yaw = wrap_angle(heading)
        return off

    def emit(
        self,
        d_pos: np.ndarray,
        d_yaw: float = 0.0,
        d_fingers: np.ndarray | None = None,
        *,
        d_rot: np.ndarray | None = None,
    ) -> Action:
        """One action from desired deltas (clipped to the bounds); updates the target mirror.

        ``d_rot`` (a world-frame rotation increment, rad) replaces the levelling and ``d_yaw``: used to
        tilt the hand on purpose (see :attr:`levelling`).
        """
        # the float operations of: action = zeros(8, float32); action[0:3] = d_pos + tremor;
        # action[3:6] = d_rot or level + [0, 0, d_yaw]; action[6:8] = d_fingers (in Python floats)
        d_pos = np.asarray(d_pos, dtype=np.float64)
        if d_pos.shape != (3,) or (d_rot is not None and np.shape(d_rot) != (3,)):
            return self._emit_broadcast(d_pos, d_yaw, d_fingers, d_rot)
        if d_fingers is not None and np.shape(d_fingers) != (2,):
            return self._emit_broadcast(d_pos, d_yaw, d_fingers, d_rot)
        n0, n1, n2 = self._tremor().tolist()
        p0, p1, p2 = d_pos.tolist()
        values = [p0 + n0, p1 + n1, p2 + n2]
        if d_rot is not None:
            values += np.asarray(d_rot, dtype=np.float64).tolist()
        else:
            l0, l1, l2 = self._level_values() if self.levelling else (0.0, 0.0, 0.0)
            values += (l0 + 0.0, l1 + 0.0, l2 + float(d_yaw))
        values += (0.0, 0.0) if d_fingers is None else np.asarray(d_fingers, dtype=np.float64).tolist()
        return self.mirror(np.array(values, dtype=np.float32))

    def _emit_broadcast(self, d_pos, d_yaw, d_fingers, d_rot) -> Action:
        """:meth:`emit` for deltas that broadcast (e.g. a scalar finger delta), in numpy."""
        action = np.zeros(F.ACTION_DIM, dtype=np.float32)
        action[0:3] = d_pos + self._tremor()
        if d_rot is not None:
            action[3:6] = d_rot
        else:
            level = self._level() if self.levelling else np.zeros(3)
            action[3:6] = level + np.array([0.0, 0.0, d_yaw])
        if d_fingers is not None:
            action[6:8] = d_fingers
        return self.mirror(action)

    def mirror(self, action: np.ndarray) -> Action:
        """Clip ``action`` to the bounds and update the target mirror as the controller will; returns the
        clipped float32 action. Also for actions produced by another mover (a task solver's)."""
        action = _clip(np.asarray(action, dtype=np.float32), F.ACTION_LOW, F.ACTION_HIGH)
        before = (self.target, self.rot_target, self.finger_target, self.ee, self.rot_now, self.fingers_now)
        self._mirror_rotation(action[3:6].astype(np.float64))
        # clip(clip(target + a, workspace), ee -/+ lead) and the same for the fingers, in Python floats
        a = action.tolist()
        t, ee, lead = self.target.tolist(), self.ee.tolist(), controller.MAX_POS_LEAD
        for i in range(3):
            v = t[i] + a[i]
            v = _clamp(v, _WS_LO[i], _WS_HI[i])
            t[i] = _clamp(v, ee[i] - lead, ee[i] + lead)
        self.target = np.array(t)
        self.yaw = wrap_angle(self.yaw + a[5])
        f, now, lead = self.finger_target.tolist(), self.fingers_now.tolist(), controller.MAX_FINGER_LEAD
        f_lo, f_hi = layout.FINGER_RANGE
        for i in range(2):
            v = _clamp(f[i] + a[6 + i], now[i] - lead, now[i] + lead)
            f[i] = _clamp(v, f_lo, f_hi)
        self.finger_target = np.array(f)
        self._last_mirror = (action, before, (self.target, self.rot_target, self.finger_target))
        return action

    def follow(self, leader: Mover, action: np.ndarray) -> Action:
        """:meth:`mirror` of the action that ``leader`` just returned (a task solver's mover driving the same
        controller): the same result, without computing it twice when it is the same computation.

        When ``action`` is the array that ``leader``'s last :meth:`mirror` returned and this mover's state
        was, bit for bit, the one that mirror started from (targets, end effector, orientation, fingers),
        mirroring it here would repeat that computation on the same floats (clipping is idempotent): the
        targets are taken from ``leader`` and only the yaw integral, which each mover keeps for itself, is
        updated. Anything else goes through :meth:`mirror`. The arrays taken are never written in place
        (every update assigns new ones), so sharing them is safe.
        """
        last = leader._last_mirror
        if last is None or action is not last[0] or not self._state_is(last[1]):
            return self.mirror(action)
        self.target, self.rot_target, self.finger_target = last[2]
        self.yaw = wrap_angle(self.yaw + float(action[5]))
        self._last_mirror = None
        return action.copy()

    def _state_is(self, state: tuple) -> bool:
        """Whether (target, rot_target, finger_target, ee, rot_now, fingers_now) are ``state``'s, bit for bit."""
        mine = (self.target, self.rot_target, self.finger_target, self.ee, self.rot_now, self.fingers_now)
        for a, b in zip(mine, state, strict=True):
            if a is not b and (a.dtype != b.dtype or a.shape != b.shape or a.tobytes() != b.tobytes()):
                return False
        return True

    def _level(self) -> np.ndarray:
        """World-frame rotation increment that turns the orientation target towards level (same yaw)."""
        return np.array(self._level_values())

    def _level_values(self) -> list[float]:
        """:meth:`_level` as three Python floats.

        The increment depends on the orientation target alone. While the target is level and the yaw is not
        commanded, the mirror keeps the same array from step to step (no rotation to apply), so the last
        result is reused for the same array (never written in place: every update assigns a new one).
        """
        r = self.rot_target
        last = self._last_level
        if last is not None and last[0] is r:
            return list(last[1])
        values = self._level_values_of(r)
        self._last_level = (r, tuple(values))
        return values

    def _level_values_of(self, r: np.ndarray) -> list[float]:
        yaw = _heading(r)
        c, s = np.cos(yaw), np.sin(yaw)
        level = np.array([c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]).reshape(3, 3)
        x, y, _ = _log_rotation_values(level @ r.T)  # its z (yaw) is commanded separately: 0
        norm = _norm(np.array([x, y, 0.0]))
        limit = LEVEL_RATE * DT
        if norm > limit:
            scale = limit / norm
            return [x * scale, y * scale, 0.0 * scale]
        return [x, y, 0.0]

    def _mirror_rotation(self, rotvec: np.ndarray) -> None:
        """Apply a world-frame increment to the target and leash it to the actual orientation, as the
        controller does (in the home-relative frame, where world-frame increments act the same way)."""
        if _norm(rotvec) >= 1e-12 or not _identity_product_exact(self.rot_target):
            self.rot_target = _exp_rotation(rotvec) @ self.rot_target
        err = np.array(_log_rotation_values(self.rot_now.T @ self.rot_target))
        angle = _norm(err)
        if angle > controller.MAX_ROT_LEAD:
            self.rot_target = self.rot_now @ _exp_rotation(err * (controller.MAX_ROT_LEAD / angle))

    def idle(self) -> Action:
        """An action that keeps every target where it is."""
        return self.emit(np.zeros(3))

    def _tremor(self) -> np.ndarray:
        if self.tremor == 0.0:
            return self._noise
        gain = float(self.tremor * _TREMOR_SCALE)
        z0, z1, z2 = self.rng.standard_normal(3).tolist()
        n0, n1, n2 = self._noise.tolist()  # noise * decay + gain * z, elementwise
        self._noise = np.array(
            [n0 * _TREMOR_DECAY + gain * z0, n1 * _TREMOR_DECAY + gain * z1, n2 * _TREMOR_DECAY + gain * z2]
        )
        return self._noise

    def _finger_step(self, goal: float | None, rate: float) -> np.ndarray | None:
        if goal is None:
            return None
        return _clip(goal - self.finger_target, -rate * DT, rate * DT)

    def _yaw_step(self, goal: float | None, rate: float) -> float:
        """This step's yaw turn towards ``goal``: the short way round, unless that passes +-pi.

        Yaw is measured from home and the wrist cannot turn through +-pi (its joint stops at +-2.9 rad), so a
        turn whose short way crosses +-pi goes the long way instead, inside the wrist's range. Before
        (operator v3 and earlier) the target yaw went through +-pi while the hand stopped at the joint limit,
        up to ~45 degrees off the block's faces, and most grasps from such a wrist pose missed.
        """
        if goal is None:
            return 0.0
        turn = wrap_angle(goal - self.yaw)
        if abs(self.yaw + turn) > math.pi:
            turn -= math.copysign(2.0 * math.pi, turn)
        return float(_clamp(turn, -rate * DT, rate * DT))

    # ------------------------------------------------------------------ primitives
    def move_to(
        self,
        goal: np.ndarray,
        speed: float = DEFAULT_SPEED,
        *,
        accel: float = DEFAULT_ACCEL,
        yaw: float | None = None,
        yaw_rate: float = YAW_RATE,
        fingers: float | None = None,
        finger_rate: float = FINGER_RATE,
        tol: float = ARRIVE_TOL,
        yaw_tol: float = YAW_TOL,
        max_steps: int = 120,
        until: Callable[[], bool] | None = None,
        stall: bool = True,
    ) -> Motion:
        """Move the end effector to ``goal`` (m) at peak ``speed`` (m/s) with a trapezoidal speed profile.

        Returns True when the end effector is within ``tol`` of the goal (and the yaw within
        ``yaw_tol``), or when ``until()`` became true; False after ``max_steps`` or, with ``stall``,
        when the commanded point is reached but the hand stopped short (blocked by contact).
        """
        goal = np.clip(np.asarray(goal, dtype=np.float64), layout.WORKSPACE_LOW, layout.WORKSPACE_HIGH)
        v = 0.0
        history: list[tuple[np.ndarray, float]] = []
        for _ in range(max_steps):
            if until is not None and until():
                return True
            err = goal - self.target
            dist = _norm(err)
            yaw_err = 0.0 if yaw is None else abs(wrap_angle(yaw - self.ee_yaw))
            if _norm(goal - self.ee) < tol and yaw_err < yaw_tol:
                return True
            history.append((self.ee, yaw_err))
            # with tremor the target jitters about the goal by ~tremor every step: it is still there
            commanded = dist < 1e-4 + COMMANDED_TREMORS * self.tremor and (
                yaw is None or abs(wrap_angle(yaw - self.yaw)) < 1e-3
            )
            if stall and commanded and len(history) > STALL_STEPS:
                old_ee, old_yaw_err = history[-1 - STALL_STEPS]
                still = _norm(self.ee - old_ee) < STALL_DIST
                if (
                    still and old_yaw_err - yaw_err < YAW_STALL
                ):  # blocked by contact, or the wrist is at its limit
                    return False
            # v = min(speed, v + accel * DT, sqrt(2 accel dist)) and step = min(v * DT, dist), written out
            # (the same values; Python 3.12's min costs ~10x a comparison)
            v, cap = v + accel * DT, math.sqrt(2.0 * accel * dist)
            v = v if v < speed else speed
            v = cap if cap < v else v
            step = v * DT
            step = dist if dist < step else step
            d_pos = err * (step / dist) if dist > 1e-9 else np.zeros(3)
            yield self.emit(d_pos, self._yaw_step(yaw, yaw_rate), self._finger_step(fingers, finger_rate))
        return False

    def hold(self, steps: int, *, fingers: float | None = None, press: np.ndarray | None = None) -> Motion:
        """Stay for ``steps`` control steps; ``press`` keeps pulling the target towards a point (m)."""
        for _ in range(max(1, int(steps))):
            d_pos = np.zeros(3)
            if press is not None:
                d_pos = np.clip(np.asarray(press) - self.target, -0.005, 0.005)
            yield self.emit(d_pos, 0.0, self._finger_step(fingers, FINGER_RATE))
        return True

    def fingers(self, goal: float, rate: float = FINGER_RATE, settle_steps: int = 3) -> Motion:
        """Drive both finger targets to ``goal`` (m per finger) at ``rate`` (m/s), then settle."""
        limit = int(np.ceil(layout.FINGER_RANGE[1] / (rate * DT))) + 6
        for _ in range(limit):
            if np.all(np.abs(self.finger_target - goal) < 1e-4):
                break
            yield self.emit(np.zeros(3), 0.0, self._finger_step(goal, rate))
        yield from self.hold(settle_steps, fingers=goal)
        return True

    def tilt(self, rotvec: np.ndarray, steps: int) -> Motion:
        """Turn the hand by the world-frame rotation vector ``rotvec`` (rad) in ``steps`` equal increments,
        holding position; set :attr:`levelling` False first to keep the tilt afterwards."""
        increment = np.asarray(rotvec, dtype=np.float64) / max(1, int(steps))
        for _ in range(max(1, int(steps))):
            yield self.emit(np.zeros(3), d_rot=increment)
        return True

    def turn_to(self, yaw: float, rate: float = YAW_RATE, max_steps: int = 90) -> Motion:
        """Turn the gripper about world z to ``yaw`` (rad, relative to home) while holding position."""
        errors: list[float] = []
        for _ in range(max_steps):
            errors.append(abs(wrap_angle(yaw - self.ee_yaw)))
            if errors[-1] < YAW_TOL:
                return True
            at_goal = abs(wrap_angle(yaw - self.yaw)) < 1e-3
            if at_goal and len(errors) > STALL_STEPS and errors[-1 - STALL_STEPS] - errors[-1] < YAW_STALL:
                return False  # the wrist does not get closer
            yield self.emit(np.zeros(3), self._yaw_step(yaw, rate))
        return False


# Written for speed (they run several times per control step) with the exact float operations of the
# plain numpy forms (recorded play must stay bit-identical): norms as sqrt(v.dot(v)) (what
# np.linalg.norm computes), the trace summed left to right (as np.trace does), numpy's sin/cos/arccos.


_LAST_ROTATION: tuple[list[float], np.ndarray] = ([], _EYE3)
"""The last end-effector orientation :func:`_ee_rotation` computed: (Euler angles, matrix)."""


def _ee_rotation(euler: np.ndarray) -> np.ndarray:
    """``ee_euler_to_matrix(euler)``, read-only; the operator's and its solver's movers sync to the same
    observation every step, so the last result is returned again for the same angles (compared as floats;
    a zero angle is always recomputed, since -0.0 == 0.0 and the sign of zero reaches the matrix)."""
    global _LAST_ROTATION
    angles = euler.tolist() if isinstance(euler, np.ndarray) else [float(a) for a in euler]
    last_angles, last_matrix = _LAST_ROTATION
    if angles == last_angles and 0.0 not in angles:
        return last_matrix
    matrix = ee_euler_to_matrix(angles)
    matrix.flags.writeable = False
    _LAST_ROTATION = (angles, matrix)
    return matrix


def _heading(r: np.ndarray) -> float:
    """Heading (rad, about world z) of the rotation matrix ``r``'s x axis."""
    return float(np.arctan2(r[1, 0], r[0, 0]))


def _norm(v: np.ndarray) -> float:
    """``float(np.linalg.norm(v))`` of a float64 vector, without its Python overhead."""
    return math.sqrt(v.dot(v))


def _exp_rotation(rotvec: np.ndarray) -> np.ndarray:
    """Rotation matrix of a rotation vector (Rodrigues)."""
    angle = _norm(rotvec)
    if angle < 1e-12:
        return np.eye(3)
    k0, k1, k2 = (rotvec / angle).tolist()
    kx = np.array([[0.0, -k2, k1], [k2, 0.0, -k0], [-k1, k0, 0.0]])
    return _EYE3 + np.sin(angle) * kx + (1.0 - np.cos(angle)) * (kx @ kx)


def _clamp(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one float: min(max(x, lo), hi) with numpy's tie rule (the bound wins when equal)."""
    x = x if x > lo else lo
    return x if x < hi else hi


def _identity_product_exact(r: np.ndarray) -> bool:
    """Whether ``np.eye(3) @ r`` is bitwise ``r``: the products 1*x and 0*y are exact and adding signed
    zeros to x changes nothing, unless x is -0.0 (or r has inf/NaN)."""
    for v in r.ravel().tolist():
        if not math.isfinite(v) or (v == 0.0 and math.copysign(1.0, v) < 0.0):
            return False
    return True


def _log_rotation(r: np.ndarray) -> np.ndarray:
    """Rotation vector of a rotation matrix (angles below pi)."""
    return np.array(_log_rotation_values(r))


def _log_rotation_values(r: np.ndarray) -> list[float]:
    """:func:`_log_rotation` as three Python floats."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = r.tolist()
    cos = 0.5 * ((r00 + r11 + r22) - 1.0)
    cos = cos if cos > -1.0 else -1.0  # min(1.0, max(-1.0, cos)), bit for bit (NaN -> -1.0 as there)
    cos = cos if cos < 1.0 else 1.0
    angle = float(np.arccos(cos))
    x, y, z = r21 - r12, r02 - r20, r10 - r01
    if angle < 1e-9:
        return [0.5 * x, 0.5 * y, 0.5 * z]
    scale = angle / (2.0 * np.sin(angle))
    return [x * scale, y * scale, z * scale]
