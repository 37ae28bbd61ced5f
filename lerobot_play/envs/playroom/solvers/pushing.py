"""Non-prehensile block solvers: knock the standing block over, sweep it sideways, sweep it into the drawer.

All three use :func:`push_block`: line up behind the block, lower the fingers to the pushing height and
push along a desk direction while steering sideways to keep the pusher behind the block's centre
(closed-loop on the observed block position), until a task-specific condition holds.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator

import numpy as np

from lerobot_play.envs.playroom import layout, tasks
from lerobot_play.envs.playroom.solvers.base import ScriptedSolver, SkillContext, SolverParams
from lerobot_play.envs.playroom.solvers.common import (
    CLOSED,
    PAD_THICKNESS,
    closing_yaw,
    hand_half_extent_x,
    travel,
    xyz,
)
from lerobot_play.envs.playroom.solvers.motion import DT, Action, Motion

RAKE_OPENING = 0.02
"""Finger opening for sweeping (m per finger): a two-pad pusher 6 cm wide with a gap narrower than the block."""
DESK_PUSH_Z = layout.DESK_HEIGHT + 0.008 + layout.FINGERTIP_BELOW_EE
"""End-effector height when sweeping on the desk: the fingertips 8 mm above the desk top (m)."""
KNOCK_Z = layout.BLOCK_UPRIGHT_Z + 0.045
"""End-effector height when knocking: the pads hit the standing block's top 2 cm (m)."""
STANDOFF = 0.02
"""Free distance between the pusher and the block before the push starts (m)."""
STEER_GAIN = 0.3
"""Fraction of the sideways error between pusher and block centre corrected per step."""
MAX_STEER = 0.006
"""Largest sideways correction per step (m)."""
KNOCK_MAX_ANGLE = 1.4
"""Largest knock heading from +x (rad): the hand pushes from the robot's side of the block."""
KNOCK_MIN_RADIUS = 0.26
"""Like ``PUSHER_MIN_RADIUS`` for the knock, which pushes higher up where the arm reaches closer in (m)."""
KNOCK_SIDEWAYS_X = 0.40
"""A standing block beyond this x is knocked sideways (+-y): pushed towards +x it falls against the door (m)."""
KNOCK_START_RADIUS = 0.30
"""A knock whose start point would be nearer the base than this pushes the block sideways (m)."""
MAX_PUSH_LEAD = 0.015
"""The push target runs at most this far ahead of the hand (m): a blocked push does not wind up."""
HANDLE_FRONT_X = layout.DOOR_HANDLE_X - 0.006 - 0.004
"""The hand stays on the robot's side of this x while pushing low: the door handle bar plus 4 mm (m)."""
PUSHER_MIN_RADIUS = 0.31
"""Smallest horizontal distance of the end effector from the robot base while pushing low: nearer the base
the arm cannot keep the hand level at desk height (m)."""
PUSH_CLEAR_Z = 0.2
"""Travel height before a push: the pads clear the door handle's top (m)."""
PUSH_YAW_TOL = 0.25
"""Yaw error accepted for the pusher (rad): the wrist cannot reach every yaw everywhere."""
PUSH_ACCEL = 1.0
"""Acceleration of the push stroke (m/s^2)."""


def block_extent(scene, direction: np.ndarray) -> float:
    """Half extent of the block's footprint along the desk direction ``direction`` (m)."""
    r = scene.block_rotation()
    half = np.asarray(layout.BLOCK_HALF_SIZE)
    return float(sum(half[i] * abs(float(r[:2, i] @ direction)) for i in range(3)))


def push_block(
    solver: SkillContext,
    direction: np.ndarray,
    *,
    z: float,
    fingers: float,
    speed: float,
    push_speed: float,
    finished: Callable[[], bool],
    max_travel: float = 0.3,
    steer: bool = True,
    aim: np.ndarray | None = None,
    min_radius: float = PUSHER_MIN_RADIUS,
) -> Motion:
    """Push the block along the unit desk vector ``direction`` (or, with ``aim``, towards that desk point)
    until ``finished()``; returns it. The pusher stays on the robot's side of the door handle."""
    m, s = solver.mover, solver.scene
    d = np.asarray(direction, dtype=np.float64) / np.linalg.norm(direction)
    n = np.array([-d[1], d[0]])
    yaw = closing_yaw(n, s.block_pos[:2])  # the pads side by side across the push direction
    behind = block_extent(s, d) + PAD_THICKNESS + STANDOFF
    start = s.block_pos[:2] - d * behind
    x_max = HANDLE_FRONT_X - hand_half_extent_x(yaw, fingers)
    start = _reachable(start, x_max, min_radius)
    yield from travel(
        solver, xyz(start[0], start[1], z), speed, clear_z=max(z + 0.06, PUSH_CLEAR_Z), yaw=yaw, fingers=fingers, tol=0.008,
        yaw_tol=PUSH_YAW_TOL,
    )  # fmt: skip
    v, moved = 0.0, 0.0
    while moved < max_travel:
        if finished():
            return True
        if aim is not None:
            to_aim = np.asarray(aim) - solver.scene.block_pos[:2]
            d = to_aim / max(float(np.linalg.norm(to_aim)), 1e-6)
            n = np.array([-d[1], d[0]])
        v = min(push_speed, v + PUSH_ACCEL * DT)
        lead = float((m.target[:2] - m.ee[:2]) @ d)
        if lead > MAX_PUSH_LEAD:  # blocked: wait for the hand instead of winding the target up
            v = 0.0
        step = d * v * DT
        if steer:
            lateral = float((solver.scene.block_pos[:2] - m.target[:2]) @ n)
            step = step + n * float(np.clip(STEER_GAIN * lateral, -MAX_STEER, MAX_STEER))
        step = _reachable(m.target[:2] + step, x_max, min_radius) - m.target[:2]
        dz = float(np.clip(z - m.target[2], -0.005, 0.005))
        yield m.emit(xyz(step[0], step[1], dz), 0.0, np.clip(fingers - m.finger_target, -0.004, 0.004))
        moved += v * DT
    return finished()


def _reachable(xy: np.ndarray, x_max: float, min_radius: float) -> np.ndarray:
    """``xy`` moved in front of the door handle (x <= ``x_max``) and out of the arm's dead zone near the base."""
    xy = np.array([min(float(xy[0]), x_max), float(xy[1])])
    r = float(np.hypot(*xy))
    return xy * (min_radius / r) if r < min_radius else xy


def back_off(solver: SkillContext, direction: np.ndarray, speed: float, up: float = 0.08) -> Motion:
    """Move back against the push direction and up, clear of the block."""
    m = solver.mover
    d = np.asarray(direction, dtype=np.float64)
    return (yield from m.move_to(m.ee + xyz(-0.04 * d[0], -0.04 * d[1], up), speed, tol=0.02))


@dataclasses.dataclass(frozen=True)
class PushParams(SolverParams):
    """Parameters of a push.

    Attributes:
        angle: push direction offset from the task's nominal direction (rad).
        distance: how far to push the block (m); None = the task's default.
        push_speed: speed of the push stroke (m/s).
    """

    angle: float = 0.0
    distance: float | None = None
    push_speed: float = 0.15

    @classmethod
    def _sample_fields(cls, rng: np.random.Generator) -> dict:
        return super()._sample_fields(rng) | {"push_speed": float(rng.uniform(0.10, 0.22))}

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (0.03 <= self.push_speed <= 0.4):
            raise ValueError(f"push_speed: expected 0.03..0.4 m/s, got {self.push_speed!r}")


@dataclasses.dataclass(frozen=True)
class KnockParams(PushParams):
    """Knock parameters: ``angle`` is the push heading in the desk plane (rad, 0 = +x, away from the robot)."""

    @classmethod
    def _sample_fields(cls, rng: np.random.Generator) -> dict:
        return super()._sample_fields(rng) | {"angle": float(rng.uniform(-KNOCK_MAX_ANGLE, KNOCK_MAX_ANGLE))}

    def __post_init__(self) -> None:
        super().__post_init__()
        if abs(self.angle) > KNOCK_MAX_ANGLE:
            raise ValueError(
                f"angle: expected |angle| <= {KNOCK_MAX_ANGLE} rad (a push towards the robot would put the hand "
                f"at the door handle), got {self.angle!r}"
            )


class KnockSolver(ScriptedSolver):
    """Push the standing block high up until it topples."""

    task = "knock"
    Params = KnockParams
    params: KnockParams

    def script(self) -> Iterator[Action]:
        p = self.params
        b = self.scene.block_pos[:2]
        heading = p.angle
        if b[0] > KNOCK_SIDEWAYS_X:  # pushed away from the robot it would lean on the cabinet: push sideways
            heading = math.copysign(math.pi / 2, p.angle if p.angle != 0.0 else -float(b[1]))
        d = np.array([math.cos(heading), math.sin(heading)])
        behind = block_extent(self.scene, d) + PAD_THICKNESS + STANDOFF
        if float(np.hypot(*(b - d * behind))) < KNOCK_START_RADIUS:  # too near the base: push sideways
            tangent = np.array([-b[1], b[0]]) / float(np.linalg.norm(b))
            d = tangent if float(tangent @ d) >= 0.0 else -tangent
        toppled = lambda: self.scene.block_long_axis_up() < tasks.KNOCKED_MAX_COS - 0.1  # noqa: E731
        for _ in range(2):
            yield from push_block(
                self, d, z=KNOCK_Z, fingers=CLOSED, speed=p.speed, push_speed=p.push_speed, finished=toppled,
                max_travel=0.12, steer=False, min_radius=KNOCK_MIN_RADIUS,
            )  # fmt: skip
            yield from back_off(self, d, p.speed)
            if toppled():
                return


@dataclasses.dataclass(frozen=True)
class SweepSideParams(PushParams):
    """Sideways sweep parameters: ``angle`` tilts the push towards +x, away from the robot (rad);
    ``distance`` defaults to 0.13 m."""

    @classmethod
    def _sample_fields(cls, rng: np.random.Generator) -> dict:
        return super()._sample_fields(rng) | {
            "angle": float(rng.uniform(0.0, 0.2)),
            "distance": float(rng.uniform(0.12, 0.16)),
        }


class _SweepSideSolver(ScriptedSolver):
    Params = SweepSideParams
    params: SweepSideParams
    sign: float = 1.0

    def script(self) -> Iterator[Action]:
        p = self.params
        d = np.array([math.sin(p.angle), self.sign * math.cos(p.angle)])
        distance = p.distance if p.distance is not None else 0.13
        b0 = self.start.block_pos[:2].copy()
        far = lambda: self.sign * float(self.scene.block_pos[1] - b0[1]) >= distance  # noqa: E731
        yield from push_block(
            self, d, z=DESK_PUSH_Z, fingers=RAKE_OPENING, speed=p.speed, push_speed=p.push_speed, finished=far,
            max_travel=distance + 0.12,
        )  # fmt: skip
        yield from back_off(self, d, p.speed)


class SweepLeftSolver(_SweepSideSolver):
    """Push the lying block 10+ cm to the left (+y) along the desk."""

    task = "sweep_left"
    sign = 1.0


class SweepRightSolver(_SweepSideSolver):
    """Push the lying block 10+ cm to the right (-y) along the desk."""

    task = "sweep_right"
    sign = -1.0


class SweepSolver(ScriptedSolver):
    """Push the block off the desk's right edge (-y) into the open drawer below."""

    task = "sweep"
    Params = PushParams
    params: PushParams

    def script(self) -> Iterator[Action]:
        p = self.params
        heading = -math.pi / 2 + float(np.clip(p.angle, -0.2, 0.2))
        d = np.array([math.cos(heading), math.sin(heading)])
        aim = np.array([float(np.mean(layout.DRAWER_INNER_X)), layout.DESK_Y[0] - 0.08])
        fallen = lambda: float(self.scene.block_pos[2]) < layout.DESK_HEIGHT - 0.03  # noqa: E731
        yield from push_block(
            self, d, z=DESK_PUSH_Z, fingers=RAKE_OPENING, speed=p.speed, push_speed=p.push_speed, finished=fallen,
            max_travel=0.35, aim=aim,
        )  # fmt: skip
        yield from back_off(self, d, p.speed, up=0.12)
        yield from self.mover.hold(10)
