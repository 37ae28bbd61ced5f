"""Free behaviour a person shows between tasks: reaching to random places, hovering, fiddling with the
gripper, nudging the block, pausing, carrying the held block around. Same generator interface as
:mod:`lerobot_play.operators.skills`, on the solvers' motion library."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.solvers.common import CLOSED, OPEN, travel, xyz
from lerobot_play.envs.playroom.solvers.motion import DT
from lerobot_play.envs.playroom.solvers.pushing import push_block
from lerobot_play.operators.skills import Motion, draw_speed

if TYPE_CHECKING:
    from lerobot_play.operators.play_operator import OperatorContext

REACH_LOW = np.array([0.15, -0.45, 0.04])
"""Lower corner of the box random reaches aim into (m)."""
REACH_HIGH = np.array([0.62, 0.45, 0.35])
"""Upper corner of the box random reaches aim into (m)."""
NUDGE_Z = 0.035
"""End-effector height of a nudge: the pads touch the lying block's side (m)."""


def reach_random(ctx: OperatorContext) -> Motion:
    """Reach to a random point above the desk, sometimes turning the wrist on the way."""
    goal = ctx.rng.uniform(REACH_LOW, REACH_HIGH)
    yaw = float(ctx.rng.uniform(-1.2, 1.2)) if ctx.rng.random() < 0.4 else None
    speed = draw_speed(ctx.rng, 0.1, 0.4)
    yield from travel(ctx, goal, speed, clear_z=max(0.12, float(goal[2])), yaw=yaw, tol=0.02, yaw_tol=0.2)


def hover(ctx: OperatorContext) -> Motion:
    """Hover over an object of interest for a moment, as if deciding what to do next."""
    rng, s = ctx.rng, ctx.scene
    points = [
        xyz(s.block_pos[0], s.block_pos[1], s.block_pos[2] + rng.uniform(0.08, 0.18)),
        xyz(*layout.BUTTON_XY[rng.integers(3)], rng.uniform(0.1, 0.2)),
        xyz(layout.DRAWER_HANDLE_X, layout.DRAWER_HOOK_Y_CLOSED - s.drawer, rng.uniform(0.08, 0.2)),
        xyz(layout.DOOR_HANDLE_X - 0.05, layout.DOOR_HANDLE_Y_CLOSED - s.door, rng.uniform(0.15, 0.25)),
    ]
    goal = points[rng.integers(len(points))]
    yield from travel(ctx, goal, draw_speed(rng), clear_z=float(goal[2]), tol=0.03)
    yield from ctx.mover.hold(round(rng.uniform(0.3, 1.5) / DT))


def fiddle_gripper(ctx: OperatorContext) -> Motion:
    """Open and close the gripper a few times at varying speeds."""
    rng = ctx.rng
    for _ in range(rng.integers(1, 4)):
        yield from ctx.mover.fingers(rng.uniform(CLOSED, OPEN), rate=rng.uniform(0.04, 0.14), settle_steps=2)
    yield from ctx.mover.fingers(float(rng.choice([CLOSED, OPEN])), rate=rng.uniform(0.05, 0.12))


def pause(ctx: OperatorContext) -> Motion:
    """Do nothing for a while (the hand still trembles slightly)."""
    yield from ctx.mover.hold(round(ctx.rng.uniform(0.3, 2.0) / DT))


def nudge_block(ctx: OperatorContext) -> Motion:
    """Give the lying block a small push in a random direction (the solvers' push, a short stroke)."""
    rng = ctx.rng
    angle = rng.uniform(-np.pi, np.pi)
    start = ctx.scene.block_pos[:2].copy()
    distance = rng.uniform(0.01, 0.05)
    moved = lambda: float(np.linalg.norm(ctx.scene.block_pos[:2] - start)) >= distance  # noqa: E731
    yield from push_block(
        ctx, np.array([np.cos(angle), np.sin(angle)]), z=NUDGE_Z, fingers=CLOSED, speed=draw_speed(rng),
        push_speed=rng.uniform(0.08, 0.2), finished=moved, max_travel=distance + 0.04,
    )  # fmt: skip
    yield from ctx.mover.move_to(ctx.mover.ee + xyz(0, 0, 0.08), draw_speed(rng), tol=0.02)


def wave_block(ctx: OperatorContext) -> Motion:
    """Carry the held block around for a moment (then the operator decides where to put it)."""
    for _ in range(ctx.rng.integers(1, 3)):
        goal = ctx.rng.uniform(REACH_LOW + [0.05, 0.2, 0.1], REACH_HIGH - [0.05, 0.1, 0.05])
        yield from ctx.mover.move_to(goal, draw_speed(ctx.rng), tol=0.03, max_steps=90)
