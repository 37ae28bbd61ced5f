"""Shelf solvers: put the block into the shelf cubby on the cabinet, and take it out onto the desk."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

import numpy as np

from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.solvers.base import ScriptedSolver
from lerobot_play.envs.playroom.solvers.common import retreat_up, travel, xyz
from lerobot_play.envs.playroom.solvers.grasping import (
    FLAT_GRASP_ABOVE_CENTRE,
    SHELF_OPEN,
    GraspParams,
    grasp_block,
)
from lerobot_play.envs.playroom.solvers.motion import Action

SHELF_TRAVEL_Z = 0.32
"""End-effector height for moves into or out of the cubby: the held block clears its 0.23 m walls (m)."""
SHELF_CENTRE = (float(np.mean(layout.SHELF_INNER_X)), float(np.mean(layout.SHELF_INNER_Y)))
"""Middle of the cubby floor (m)."""
RELEASE_ABOVE_FLOOR = 0.008
"""Height of the held block's underside above the floor it is put on when the fingers open (m)."""


@dataclasses.dataclass(frozen=True)
class ShelfParams(GraspParams):
    """Parameters of a shelf move.

    Attributes:
        place_x: where the block goes, x (m); None = the cubby centre (put) or the play area (pull).
        place_y: where the block goes, y (m); None = as for ``place_x``.
    """

    lift_z: float = SHELF_TRAVEL_Z
    place_x: float | None = None
    place_y: float | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("place_x", "place_y"):
            v = getattr(self, name)
            if v is not None and not np.isfinite(v):
                raise ValueError(f"{name}: expected a finite position (m) or None, got {v!r}")


@dataclasses.dataclass(frozen=True)
class PutIntoShelfParams(ShelfParams):
    """Shelf parameters; ``place_x``/``place_y`` are drawn inside the cubby, away from its walls."""

    @classmethod
    def _sample_fields(cls, rng: np.random.Generator) -> dict:
        return super()._sample_fields(rng) | {
            "place_x": float(rng.uniform(0.625, 0.665)),
            "place_y": float(rng.uniform(0.10, 0.20)),
        }


@dataclasses.dataclass(frozen=True)
class PullOutOfShelfParams(ShelfParams):
    """Shelf parameters; ``place_x``/``place_y`` are drawn in the middle of the play area on the desk."""

    @classmethod
    def _sample_fields(cls, rng: np.random.Generator) -> dict:
        return super()._sample_fields(rng) | {
            "place_x": float(rng.uniform(0.32, 0.42)),
            "place_y": float(rng.uniform(-0.05, 0.15)),
        }


def _grasp_carry_release(
    solver: ScriptedSolver,
    p: ShelfParams,
    floor_point: np.ndarray,
    *,
    tol: float,
    settle_steps: int,
    retreat_z: float,
) -> Iterator[Action]:
    """Grasp the block with the solver's parameters ``p``, carry it over the shelf walls to ``floor_point``
    (x, y and the height of the surface it goes on, m), let go there and move up to ``retreat_z`` (m)."""
    if not (yield from grasp_block(solver, p, lift_z=max(p.lift_z, SHELF_TRAVEL_Z))):
        return
    z = floor_point[2] + layout.BLOCK_HALF_SIZE[2] + FLAT_GRASP_ABOVE_CENTRE + RELEASE_ABOVE_FLOOR
    release = xyz(floor_point[0], floor_point[1], z)
    yield from travel(solver, release, p.speed, clear_z=SHELF_TRAVEL_Z, tol=tol)
    yield from solver.mover.fingers(SHELF_OPEN, settle_steps=settle_steps)
    yield from retreat_up(solver, retreat_z, p.speed)


class PutIntoShelfSolver(ScriptedSolver):
    """Grasp the block, carry it over the cubby, lower it in and let go."""

    task = "put_into_shelf"
    Params = PutIntoShelfParams
    params: PutIntoShelfParams

    def script(self) -> Iterator[Action]:
        p: ShelfParams = self.params
        x = p.place_x if p.place_x is not None else SHELF_CENTRE[0]
        y = p.place_y if p.place_y is not None else SHELF_CENTRE[1]
        floor = layout.CABINET_TOP_Z
        yield from _grasp_carry_release(
            self, p, xyz(x, y, floor), tol=0.008, settle_steps=4, retreat_z=SHELF_TRAVEL_Z
        )


class PullOutOfShelfSolver(ScriptedSolver):
    """Grasp the block in the cubby, lift it out and put it down on the desk."""

    task = "pull_out_of_shelf"
    Params = PullOutOfShelfParams
    params: PullOutOfShelfParams

    def script(self) -> Iterator[Action]:
        p: ShelfParams = self.params
        x = p.place_x if p.place_x is not None else float(np.mean(layout.BLOCK_PLAY_X))
        y = p.place_y if p.place_y is not None else 0.10
        yield from _grasp_carry_release(
            self, p, xyz(x, y, layout.DESK_HEIGHT), tol=0.01, settle_steps=3, retreat_z=0.15
        )
