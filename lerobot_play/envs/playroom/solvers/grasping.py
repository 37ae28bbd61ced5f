"""Block grasping: the shared :func:`grasp_block` skill and the grasp_flat / grasp_upright / grasp_lift solvers.

The grasp closes the fingers across a 0.05 m face of the block (for a lying block: perpendicular to its
long axis), checks the hold through the finger openings and retries from above when it missed. In the
drawer the grasp point is shifted along y so that neither open finger lands on the front panel or the
desk edge.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

import numpy as np

from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.solvers.base import ScriptedSolver, SolverParams
from lerobot_play.envs.playroom.solvers.common import (
    CLOSED,
    OPEN,
    PAD_THICKNESS,
    closing_yaw,
    grasp_axis,
    holding,
    travel,
    xyz,
)
from lerobot_play.envs.playroom.solvers.motion import Action, Motion

UPRIGHT_GRASP_ABOVE_CENTRE = 0.02
"""End-effector height above the centre of a standing block when grasping (m)."""
FLAT_GRASP_ABOVE_CENTRE = 0.005
"""End-effector height above the centre of a lying block when grasping (m)."""
DRAWER_GRASP_ABOVE_CENTRE = 0.008
"""Same in the drawer: keeps the palm above the desk top next to the drawer (m)."""
DRAWER_OPEN = 0.031
"""Finger opening for a grasp in the drawer (m): 6 mm clearance to the block, narrow enough to fit."""
SHELF_OPEN = 0.032
"""Finger opening for a grasp in the shelf cubby (m): the open fingers stay clear of its back wall."""
DRAWER_CLEARANCE = 0.003
"""Gap kept between an open finger and the drawer's front panel or the desk edge (m)."""
APPROACH_ABOVE = 0.07
"""The hand lines up this far above the grasp point before the final descent (m)."""
MAX_GRASP_TRIES = 2
"""Grasp attempts before the skill gives up."""


@dataclasses.dataclass(frozen=True)
class GraspParams(SolverParams):
    """Parameters of a grasp.

    Attributes:
        along: grasp point offset along the long axis of a lying block (m).
        height: extra end-effector height over the default grasp height (m).
        close_rate: finger closing speed (m/s).
        lift_z: end-effector height to lift the block to (m).
    """

    along: float = 0.0
    height: float = 0.0
    close_rate: float = 0.12
    lift_z: float = 0.17

    @classmethod
    def _sample_fields(cls, rng: np.random.Generator) -> dict:
        return super()._sample_fields(rng) | {
            "along": float(rng.uniform(-0.015, 0.015)),
            "height": float(rng.uniform(-0.002, 0.006)),
            "close_rate": float(rng.uniform(0.08, 0.15)),
            "lift_z": float(rng.uniform(0.15, 0.24)),
        }

    def __post_init__(self) -> None:
        super().__post_init__()
        if abs(self.along) > 0.03:
            raise ValueError(
                f"along: expected |along| <= 0.03 m (the block is 0.1 m long), got {self.along!r}"
            )
        if not (0.12 <= self.lift_z <= 0.40):
            raise ValueError(f"lift_z: expected 0.12..0.40 m, got {self.lift_z!r}")


def _in_drawer(solver: ScriptedSolver) -> bool:
    return float(solver.scene.block_pos[2]) < layout.DESK_HEIGHT - 0.02


def grasp_point(
    solver: ScriptedSolver, p: GraspParams, yaw: float | None = None
) -> tuple[np.ndarray, float, float]:
    """Where to put the end effector to grasp the block now: (point, gripper yaw, finger opening).

    ``yaw`` overrides the gripper yaw (it must close across a 0.05 m face)."""
    s = solver.scene
    yaw = closing_yaw(grasp_axis(s), s.block_pos[:2]) if yaw is None else yaw
    if s.block_long_axis_up() > 0.7:
        point = s.block_pos + xyz(0.0, 0.0, UPRIGHT_GRASP_ABOVE_CENTRE + p.height)
        return point, yaw, OPEN
    long_axis = s.block_rotation()[:, 0]
    point = s.block_pos + long_axis * p.along
    if not _in_drawer(solver):
        opening = SHELF_OPEN if s.block_pos[2] > layout.CABINET_TOP_Z else OPEN
        return xyz(point[0], point[1], s.block_pos[2] + FLAT_GRASP_ABOVE_CENTRE + p.height), yaw, opening
    # in the drawer: stay between the front panel and the desk edge with both (open) fingers
    reach = DRAWER_OPEN + PAD_THICKNESS + DRAWER_CLEARANCE
    panel = layout.DRAWER_INNER_Y_CLOSED[0] - s.drawer
    y = float(np.clip(s.block_pos[1], panel + reach, layout.DESK_Y[0] - reach))
    x = float(np.clip(point[0], layout.DRAWER_HANDLE_X - 0.02, layout.DRAWER_HANDLE_X + 0.02))
    return xyz(x, y, s.block_pos[2] + DRAWER_GRASP_ABOVE_CENTRE + max(p.height, 0.0)), yaw, DRAWER_OPEN


def grasp_block(
    solver: ScriptedSolver, p: GraspParams, lift_z: float | None = None, yaw: float | None = None
) -> Motion:
    """Grasp the block wherever it lies (desk, drawer, shelf) and lift it to ``lift_z`` (default: at least
    0.1 m up); returns whether it is held. ``yaw`` overrides the gripper yaw of the first attempt."""
    m = solver.mover
    if holding(solver.scene) and np.all(m.finger_target < solver.scene.fingers):  # already in the hand
        target = lift_z if lift_z is not None else max(p.lift_z, float(m.ee[2]))
        yield from m.move_to(xyz(m.ee[0], m.ee[1], target), 0.7 * p.speed, tol=0.015)
        return holding(solver.scene)
    for attempt in range(MAX_GRASP_TRIES):
        point, yaw, opening = grasp_point(solver, p, yaw if attempt == 0 else None)
        clear = max(point[2] + APPROACH_ABOVE, 0.14)
        yield from travel(
            solver, point + xyz(0, 0, APPROACH_ABOVE), p.speed, clear_z=clear, yaw=yaw, fingers=opening
        )
        yield from m.move_to(point, 0.5 * p.speed, yaw=yaw, fingers=opening, tol=0.005, max_steps=60)
        yield from m.fingers(CLOSED, rate=p.close_rate, settle_steps=4)
        if holding(solver.scene):
            target = lift_z if lift_z is not None else max(p.lift_z, point[2] + 0.1)
            yield from m.move_to(xyz(m.ee[0], m.ee[1], target), 0.7 * p.speed, tol=0.015)
            if holding(solver.scene):
                return True
        yield from m.fingers(opening, settle_steps=2)
        yield from m.move_to(m.ee + xyz(0, 0, 0.06), p.speed, tol=0.015)
    return False


class _GraspSolver(ScriptedSolver):
    Params = GraspParams
    params: GraspParams

    def script(self) -> Iterator[Action]:
        yield from grasp_block(self, self.params)
        yield from self.mover.hold(5)


class GraspFlatSolver(_GraspSolver):
    """Grasp the block lying flat on the desk and lift it."""

    task = "grasp_flat"


class GraspUprightSolver(_GraspSolver):
    """Grasp the standing block high up and lift it."""

    task = "grasp_upright"


class GraspLiftSolver(_GraspSolver):
    """Take the block out of the open drawer."""

    task = "grasp_lift"
