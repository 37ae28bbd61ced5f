"""Drawer and sliding-door solvers.

- Open the drawer: hook the closed fingers into the gap between the handle bar and the front panel and
  pull towards -y until the drawer is open far enough.
- Close the drawer: push the handle bar's outer face towards +y until it is shut.
- Open / close the sliding door: push the vertical handle bar sideways with the closed fingers.

Every pull or push is closed-loop on the fixture's joint position (read from the observation) and is
retried from a fresh approach if it stalled short of the goal.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

import numpy as np

from lerobot_play.envs.playroom import layout, tasks
from lerobot_play.envs.playroom.solvers.base import ScriptedSolver, SolverParams
from lerobot_play.envs.playroom.solvers.common import CLOSED, PAD_THICKNESS, travel, xyz
from lerobot_play.envs.playroom.solvers.motion import Action

HOOK_Z = -0.01
"""End-effector height in the drawer-handle gap: the pads reach the handle bar's middle (m)."""
DRAWER_HANDLE_OUTER_Y_CLOSED = -0.426
"""y of the handle bar's outer face with the drawer closed (m); it moves by -drawer."""
PUSH_GAP = 0.02
"""Free space left between the closed fingers and the face they are about to push (m)."""
DOOR_PUSH_X = 0.478
"""End-effector x when pushing the door handle: the pads hit the bar, not its posts (m)."""
DOOR_PUSH_Z = 0.125
"""End-effector height when pushing the door handle: the pads cover the bar's upper half (m)."""
DOOR_HANDLE_HALF_Y = 0.01
"""Half width of the door handle bar along y (m)."""
MAX_TRIES = 2
"""Approach-and-push attempts before a solver gives up."""


@dataclasses.dataclass(frozen=True)
class FixtureParams(SolverParams):
    """Parameters of a drawer or door move.

    Attributes:
        goal: the joint position to move the fixture to (m); None = the task's default.
        offset: sideways offset of the contact point along the handle (m).
        push_speed: speed of the pull/push stroke (m/s).
    """

    goal: float | None = None
    offset: float = 0.0
    push_speed: float = 0.15

    @classmethod
    def _sample_fields(cls, rng: np.random.Generator) -> dict:
        return super()._sample_fields(rng) | {
            "offset": float(rng.uniform(-0.015, 0.015)),
            "push_speed": float(rng.uniform(0.10, 0.22)),
        }

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (0.03 <= self.push_speed <= 0.4):
            raise ValueError(f"push_speed: expected 0.03..0.4 m/s, got {self.push_speed!r}")
        if abs(self.offset) > 0.02:
            raise ValueError(
                f"offset: expected |offset| <= 0.02 m (the handles are short), got {self.offset!r}"
            )


class _DrawerSolver(ScriptedSolver):
    """Approach the handle, stroke along y until the drawer is at the goal, back off; retried if short."""

    Params = FixtureParams
    params: FixtureParams
    default_goal: float = 0.0
    retreat_dy: float = 0.0  # y move of the back-off after the stroke (m)

    def goal(self) -> float:
        g = self.params.goal if self.params.goal is not None else self.default_goal
        return float(np.clip(g, 0.0, layout.DRAWER_TRAVEL))

    def script(self) -> Iterator[Action]:
        p, m = self.params, self.mover
        goal = self.goal()
        x = layout.DRAWER_HANDLE_X + p.offset
        for _ in range(MAX_TRIES):
            start, end, tol = self.stroke(x, goal)
            yield from travel(self, start, p.speed, clear_z=0.12, yaw=0.0, fingers=CLOSED, tol=tol)
            done = lambda: self.at_goal(goal)  # noqa: E731
            yield from m.move_to(end, p.push_speed, until=done, tol=0.004, max_steps=90)
            yield from m.move_to(xyz(x, m.ee[1] + self.retreat_dy, 0.10), p.speed, tol=0.02)
            if self.reached():
                return

    def stroke(self, x: float, goal: float) -> tuple[np.ndarray, np.ndarray, float]:
        """(start point, end point, start tolerance) of the pull or push stroke (m)."""
        raise NotImplementedError

    def at_goal(self, goal: float) -> bool:
        """Whether the stroke has moved the drawer to ``goal``."""
        raise NotImplementedError

    def reached(self) -> bool:
        """Whether the drawer is where the task wants it (else the solver tries again)."""
        raise NotImplementedError


class OpenDrawerSolver(_DrawerSolver):
    """Hook behind the drawer handle and pull the drawer open."""

    task = "open_drawer"
    default_goal = 0.14
    retreat_dy = 0.01

    def stroke(self, x: float, goal: float) -> tuple[np.ndarray, np.ndarray, float]:
        hook_y = layout.DRAWER_HOOK_Y_CLOSED - self.scene.drawer
        end_y = layout.DRAWER_HOOK_Y_CLOSED - goal - PAD_THICKNESS - 0.01
        return xyz(x, hook_y, HOOK_Z), xyz(x, end_y, HOOK_Z), 0.006

    def at_goal(self, goal: float) -> bool:
        return self.scene.drawer >= goal - 0.005

    def reached(self) -> bool:
        return self.scene.drawer > tasks.DRAWER_OPEN_MIN


class CloseDrawerSolver(_DrawerSolver):
    """Push the drawer handle towards +y until the drawer is shut."""

    task = "close_drawer"
    default_goal = 0.0
    retreat_dy = -0.04

    def stroke(self, x: float, goal: float) -> tuple[np.ndarray, np.ndarray, float]:
        face = DRAWER_HANDLE_OUTER_Y_CLOSED - self.scene.drawer
        end_y = DRAWER_HANDLE_OUTER_Y_CLOSED - goal - PAD_THICKNESS + 0.008
        z = layout.DRAWER_HANDLE_Z
        return xyz(x, face - PAD_THICKNESS - PUSH_GAP, z), xyz(x, end_y, z), 0.008

    def at_goal(self, goal: float) -> bool:
        return self.scene.drawer <= goal + 0.005

    def reached(self) -> bool:
        return self.scene.drawer < tasks.DRAWER_CLOSED_MAX


class _DoorSolver(ScriptedSolver):
    Params = FixtureParams
    params: FixtureParams
    default_goal: float = 0.0

    def script(self) -> Iterator[Action]:
        p, m = self.params, self.mover
        goal = float(np.clip(p.goal if p.goal is not None else self.default_goal, 0.0, layout.DOOR_TRAVEL))
        z = DOOR_PUSH_Z + 0.5 * p.offset  # a little higher or lower on the bar
        for _ in range(MAX_TRIES):
            side = 1.0 if goal > self.scene.door else -1.0  # opening moves the handle to -y: push from +y
            handle_y = layout.DOOR_HANDLE_Y_CLOSED - self.scene.door
            contact = DOOR_HANDLE_HALF_Y + PAD_THICKNESS
            start = xyz(DOOR_PUSH_X, handle_y + side * (contact + PUSH_GAP), z)
            yield from travel(self, start, p.speed, clear_z=0.2, yaw=0.0, fingers=CLOSED, tol=0.008)
            done = lambda side=side: side * (self.scene.door - goal) >= -0.005  # noqa: E731
            end_y = layout.DOOR_HANDLE_Y_CLOSED - goal + side * (contact - 0.01)
            yield from m.move_to(
                xyz(DOOR_PUSH_X, end_y, z), p.push_speed, until=done, tol=0.004, max_steps=120
            )
            yield from m.move_to(xyz(DOOR_PUSH_X - 0.06, m.ee[1] + side * 0.02, 0.2), p.speed, tol=0.02)
            if self.reached():
                return

    def reached(self) -> bool:
        """Whether the door is where the task wants it."""
        raise NotImplementedError


class OpenSlidingSolver(_DoorSolver):
    """Push the door handle to the right (-y) until the door is open."""

    task = "open_sliding"
    default_goal = 0.265

    def reached(self) -> bool:
        return self.scene.door > tasks.DOOR_RIGHT_MIN


class CloseSlidingSolver(_DoorSolver):
    """Push the door handle to the left (+y) until the door is closed."""

    task = "close_sliding"
    default_goal = 0.0

    def reached(self) -> bool:
        return self.scene.door < tasks.DOOR_LEFT_MAX
