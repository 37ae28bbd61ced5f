"""Smooth, human-like motion through the 8-D delta action interface.

:class:`Hand` is the operator's "motor system". It keeps an exact mirror of the env controller's
Cartesian and finger targets (the controller integrates the deltas, clips the position target to the
workspace and leashes it to the actual end effector, see ``envs/playroom/controller.py``), and offers
motion primitives as *generators* that yield one action per 30 Hz step:

- :meth:`Hand.move_to`: a bell-shaped speed profile (smooth start, smooth stop) towards a goal, with
  per-move speed, Ornstein-Uhlenbeck tremor and an optional gripper-yaw and finger goal;
- :meth:`Hand.hold`: stay (tremor only) for a while, optionally pressing towards a point;
- :meth:`Hand.fingers`: open/close the gripper at a chosen rate.

Every action is clipped to ``features.ACTION_LOW/HIGH``, exactly what a policy can output.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.state import euler_xyz_to_matrix

DT = 1.0 / F.FPS
"""Control period (s)."""
MAX_POS_LEAD = 0.05
"""Controller leash of the position target to the actual end effector, per axis (m) (controller.py)."""
MAX_FINGER_LEAD = 0.012
"""Controller leash of the finger targets to the actual opening (m) (controller.py)."""
MAX_ROT_LEAD = 0.35
"""Controller leash of the orientation target to the actual orientation (rad) (controller.py)."""
MAX_YAW_LAG = 0.5
"""Largest gap kept between the yaw setpoint and the measured yaw (rad); a wrist that cannot follow
(joint limit, contact) makes the setpoint give in instead of winding up."""
ROT_STEP = 0.06
"""Largest orientation correction per step and axis (rad); the action bound is 0.1."""
TREMOR_SIGMA = 0.0012
"""Stationary standard deviation of the positional tremor (m per step)."""
TREMOR_TAU_S = 0.25
"""Correlation time of the tremor (s): an Ornstein-Uhlenbeck process, not white noise."""
YAW_TREMOR_SIGMA = 0.004
"""Stationary standard deviation of the yaw tremor (rad per step)."""
ARRIVE_TOL = 0.012
"""End-effector distance to a goal that counts as arrived (m)."""
STALL_STEPS = 15
"""A move that made less than ``STALL_DIST`` progress over this many steps is over (blocked)."""
STALL_DIST = 0.004
"""See ``STALL_STEPS`` (m)."""
YAW_RATE = 1.2
"""Default gripper yaw rate (rad/s)."""
FINGER_RATE = 0.1
"""Default finger speed (m/s per finger), 0.0033 m per step (bound 0.005)."""

Action = np.ndarray
Motion = Iterator[Action]


class OUNoise:
    """Ornstein-Uhlenbeck noise: x += -x dt/tau + sigma sqrt(2 dt/tau) N(0, 1), stationary std ``sigma``."""

    def __init__(self, rng: np.random.Generator, dim: int, sigma: float, tau_s: float):
        self.rng, self.sigma, self.theta = rng, sigma, DT / tau_s
        self.x = np.zeros(dim)

    def __call__(self, scale: float = 1.0) -> np.ndarray:
        self.x += -self.theta * self.x + self.sigma * np.sqrt(2 * self.theta) * self.rng.standard_normal(
            self.x.shape
        )
        return self.x * scale


def wrap_angle(a: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (a + np.pi) % (2 * np.pi) - np.pi


class Hand:
    """Mirror of the env's end-effector targets plus smooth motion primitives.

    Args:
        rng: the operator's random generator.
    """

    def __init__(self, rng: np.random.Generator):
        self.rng = rng
        self.tremor = OUNoise(rng, 3, TREMOR_SIGMA, TREMOR_TAU_S)
        self.yaw_tremor = OUNoise(rng, 1, YAW_TREMOR_SIGMA, TREMOR_TAU_S)
        self.target = np.zeros(3)
        self.yaw = 0.0  # yaw setpoint of the gripper (pointing down), rad about world z
        self.target_rot = np.eye(3)  # mirror of the controller's orientation target (relative to home)
        self.actual_rot = np.eye(3)
        self.orientation_override: np.ndarray | None = None  # hold this orientation instead of "down + yaw"
        self.finger_target = np.zeros(2)
        self.ee = np.zeros(3)
        self.ee_yaw = 0.0
        self.fingers_now = np.zeros(2)

    # ------------------------------------------------------------------ state
    def sync(self, agent_pos: np.ndarray, reset: bool = False) -> None:
        """Read the new robot state (8,); on ``reset`` the targets restart at the actual pose."""
        self.ee = np.asarray(agent_pos[0:3], dtype=np.float64)
        self.ee_yaw = float(agent_pos[5])
        self.fingers_now = np.asarray(agent_pos[6:8], dtype=np.float64)
        self.actual_rot = euler_xyz_to_matrix(agent_pos[3:6])
        lag = wrap_angle(self.yaw - self.ee_yaw)
        if abs(lag) > MAX_YAW_LAG and self.orientation_override is None:
            self.yaw = wrap_angle(
                self.ee_yaw + np.sign(lag) * MAX_YAW_LAG
            )  # the wrist cannot follow: give in
        if reset:
            self.target = self.ee.copy()
            self.yaw = self.ee_yaw
            self.target_rot = self.actual_rot.copy()
            self.orientation_override = None
            self.finger_target = self.fingers_now.copy()

    def _emit(
        self, d_pos: np.ndarray, d_yaw: float, d_fingers: np.ndarray, rotvec: np.ndarray | None = None
    ) -> Action:
        """One action: position delta, yaw-setpoint change (or a raw rotation), finger deltas."""
        action = np.zeros(F.ACTION_DIM, dtype=np.float32)
        action[0:3] = d_pos
        self.yaw = wrap_angle(self.yaw + d_yaw)
        if rotvec is None:  # steer the orientation target to "pointing down, at the yaw setpoint"
            desired = self.orientation_override if self.orientation_override is not None else _rot_z(self.yaw)
            rotvec = np.clip(_log_rot(desired @ self.target_rot.T), -ROT_STEP, ROT_STEP)
        action[3:6] = rotvec
        action[6:8] = d_fingers
        return self.mirror(action)

    def mirror(self, action: np.ndarray) -> Action:
        """Clip ``action`` to the bounds and update the controller mirror as the env will (returns it).

        Also used for actions produced elsewhere (e.g. a task solver), to keep the mirror exact.
        """
        action = np.clip(np.asarray(action, dtype=np.float32), F.ACTION_LOW, F.ACTION_HIGH)
        # mirror the controller (it uses the same end-effector reading the next step sees)
        self.target = np.clip(self.target + action[0:3], layout.WORKSPACE_LOW, layout.WORKSPACE_HIGH)
        self.target = np.clip(self.target, self.ee - MAX_POS_LEAD, self.ee + MAX_POS_LEAD)
        self.target_rot = _exp_rot(action[3:6].astype(np.float64)) @ self.target_rot
        lead = _log_rot(self.target_rot @ self.actual_rot.T)
        angle = float(np.linalg.norm(lead))
        if angle > MAX_ROT_LEAD:
            self.target_rot = _exp_rot(lead * (MAX_ROT_LEAD / angle)) @ self.actual_rot
        f = self.finger_target + action[6:8]
        f = np.clip(f, self.fingers_now - MAX_FINGER_LEAD, self.fingers_now + MAX_FINGER_LEAD)
        self.finger_target = np.clip(f, *layout.FINGER_RANGE)
        return action

    def _finger_step(self, goal: float | None, rate: float) -> np.ndarray:
        if goal is None:
            return np.zeros(2)
        return np.clip(goal - self.finger_target, -rate * DT, rate * DT)

    def _yaw_step(self, goal: float | None, rate: float) -> float:
        tremor = float(self.yaw_tremor()[0])
        if goal is None:
            return tremor * 0.3
        err = wrap_angle(goal - self.yaw)
        return float(np.clip(err, -rate * DT, rate * DT)) + tremor * 0.3

    def emit_rotation(self, rotvec: np.ndarray) -> Action:
        """One step that turns the gripper by the world-frame rotation vector ``rotvec`` (rad) in place."""
        return self._emit(self.tremor(0.3), 0.0, np.zeros(2), rotvec=np.asarray(rotvec, dtype=np.float64))

    def resync_yaw(self) -> None:
        """Take the measured gripper yaw as the yaw setpoint (after non-yaw rotations)."""
        self.yaw = self.ee_yaw

    # ------------------------------------------------------------------ primitives
    def move_to(
        self,
        goal: np.ndarray,
        speed: float,
        *,
        yaw: float | None = None,
        fingers: float | None = None,
        tol: float = ARRIVE_TOL,
        max_s: float = 4.0,
        tremor: float = 1.0,
    ) -> Motion:
        """Move the end effector to ``goal`` (m) at peak ``speed`` (m/s) with a smooth speed profile.

        Ends when the end effector is within ``tol`` of the goal (and the yaw within 0.05 rad), or
        after ``max_s`` (e.g. when blocked by contact).
        """
        goal = np.clip(np.asarray(goal, dtype=np.float64), layout.WORKSPACE_LOW, layout.WORKSPACE_HIGH)
        start_dist = max(float(np.linalg.norm(goal - self.target)), 1e-6)
        accel_s = 0.15 + 0.25 * self.rng.random()  # how long this person takes to get up to speed
        t = 0.0
        history: list[np.ndarray] = []
        while t < max_s:
            err = goal - self.target
            dist = float(np.linalg.norm(err))
            yaw_ok = yaw is None or abs(wrap_angle(yaw - self.yaw)) < 0.05
            if float(np.linalg.norm(goal - self.ee)) < tol and yaw_ok and dist < tol:
                return
            history.append(self.ee.copy())
            stalled = len(history) > STALL_STEPS and (
                float(np.linalg.norm(history[-1] - history[-1 - STALL_STEPS])) < STALL_DIST
            )
            if stalled and yaw_ok:
                return  # blocked by contact (or arrived within the leash): stop pushing
            ramp_up = min(1.0, (t + DT) / accel_s)
            ramp_down = min(1.0, np.sqrt(dist / (0.35 * start_dist + 0.02)))  # slow down on approach
            step = min(speed * DT * ramp_up * ramp_down, dist)
            d_pos = err / max(dist, 1e-9) * step + self.tremor(tremor * (0.4 + speed / 0.3))
            yield self._emit(d_pos, self._yaw_step(yaw, YAW_RATE), self._finger_step(fingers, FINGER_RATE))
            t += DT

    def hold(
        self, seconds: float, *, press: np.ndarray | None = None, fingers: float | None = None
    ) -> Motion:
        """Stay put for ``seconds`` with tremor; ``press`` keeps pushing the target towards a point."""
        for _ in range(max(1, round(seconds / DT))):
            d_pos = self.tremor(0.5)
            if press is not None:
                d_pos = d_pos + np.clip(np.asarray(press) - self.target, -0.004, 0.004)
            yield self._emit(d_pos, self._yaw_step(None, 0.0), self._finger_step(fingers, FINGER_RATE))

    def fingers(self, goal: float, rate: float = FINGER_RATE, settle_s: float = 0.15) -> Motion:
        """Drive both finger targets to ``goal`` (m) at ``rate`` (m/s), then wait ``settle_s``."""
        limit = int((0.05 / (rate * DT)) + 10)
        for _ in range(limit):
            if np.all(np.abs(self.finger_target - goal) < 1e-4):
                break
            yield self._emit(self.tremor(0.3), self._yaw_step(None, 0.0), self._finger_step(goal, rate))
        yield from self.hold(settle_s, fingers=goal)

    def rotate_to(self, yaw: float, rate: float = YAW_RATE, max_s: float = 4.0) -> Motion:
        """Turn the gripper to ``yaw`` (rad, about world z) while holding position."""
        t = 0.0
        while t < max_s and abs(wrap_angle(yaw - self.yaw)) > 0.03:
            yield self._emit(self.tremor(0.4), self._yaw_step(yaw, rate), np.zeros(2))
            t += DT


def _rot_z(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _exp_rot(v: np.ndarray) -> np.ndarray:
    """Rotation matrix of a rotation vector (Rodrigues)."""
    angle = float(np.linalg.norm(v))
    if angle < 1e-12:
        return np.eye(3)
    k = v / angle
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * kx + (1.0 - np.cos(angle)) * (kx @ kx)


def _log_rot(r: np.ndarray) -> np.ndarray:
    """Rotation vector of a rotation matrix (angle in [0, pi])."""
    cos = float(np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0))
    angle = float(np.arccos(cos))
    if angle < 1e-9:
        return np.zeros(3)
    if angle > np.pi - 1e-6:  # axis from the symmetric part
        axis = np.sqrt(np.clip((np.diag(r) + 1.0) / 2.0, 0.0, None))
        return axis * angle
    w = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return w * (angle / (2.0 * np.sin(angle)))
