"""Free behaviour a person shows between tasks: reaching to random places, hovering, fiddling with the
gripper, nudging the block, pausing. Same generator interface as :mod:`lerobot_play.operators.skills`."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from lerobot_play.envs.playroom import layout
from lerobot_play.operators.skills import CLOSED, OPEN, Motion, _speed, _xyz, push_block, travel

if TYPE_CHECKING:
    from lerobot_play.operators.play_operator import OperatorContext

REACH_LOW = np.array([0.15, -0.45, 0.04])
"""Lower corner of the box random reaches aim into (m)."""
REACH_HIGH = np.array([0.62, 0.45, 0.35])
"""Upper corner of the box random reaches aim into (m)."""


def reach_random(ctx: OperatorContext) -> Motion:
    """Reach to a random point above the desk, sometimes turning the wrist on the way."""
    goal = ctx.rng.uniform(REACH_LOW, REACH_HIGH)
    yaw = ctx.rng.uniform(-1.2, 1.2) if ctx.rng.random() < 0.4 else None
    yield from travel(ctx, goal, _speed(ctx, 0.1, 0.4), z=max(0.12, goal[2]), yaw=yaw, tol=0.02, max_s=4.0)


def hover(ctx: OperatorContext) -> Motion:
    """Hover over an object of interest for a moment, as if deciding what to do next."""
    points = [
        _xyz(*ctx.scene.block_pos[:2], ctx.scene.block_pos[2] + ctx.rng.uniform(0.08, 0.18)),
        _xyz(*layout.BUTTON_XY[ctx.rng.integers(3)], ctx.rng.uniform(0.1, 0.2)),
        _xyz(
            layout.DRAWER_HANDLE_X, layout.DRAWER_HOOK_Y_CLOSED - ctx.scene.drawer, ctx.rng.uniform(0.08, 0.2)
        ),
        _xyz(
            layout.DOOR_HANDLE_X - 0.05,
            layout.DOOR_HANDLE_Y_CLOSED - ctx.scene.door,
            ctx.rng.uniform(0.15, 0.25),
        ),
    ]
    goal = points[ctx.rng.integers(len(points))]
    yield from travel(ctx, goal, _speed(ctx), z=goal[2], tol=0.03, max_s=3.0)
    yield from ctx.hand.hold(ctx.rng.uniform(0.3, 1.5))


def fiddle_gripper(ctx: OperatorContext) -> Motion:
    """Open and close the gripper a few times at varying speeds."""
    for _ in range(ctx.rng.integers(1, 4)):
        yield from ctx.hand.fingers(
            ctx.rng.uniform(0.0, OPEN), rate=ctx.rng.uniform(0.04, 0.14), settle_s=0.05
        )
    yield from ctx.hand.fingers(ctx.rng.choice([CLOSED, OPEN]), rate=ctx.rng.uniform(0.05, 0.12))


def pause(ctx: OperatorContext) -> Motion:
    """Do nothing for a while (the hand still trembles slightly)."""
    yield from ctx.hand.hold(ctx.rng.uniform(0.3, 2.0))


def nudge_block(ctx: OperatorContext) -> Motion:
    """Give the block a small push in a random direction."""
    angle = ctx.rng.uniform(-np.pi, np.pi)
    yield from push_block(ctx, np.array([np.cos(angle), np.sin(angle)]), ctx.rng.uniform(0.01, 0.05), 0.035)


def wave_block(ctx: OperatorContext) -> Motion:
    """Carry the held block around for a moment (then the operator decides where to put it)."""
    for _ in range(ctx.rng.integers(1, 3)):
        goal = ctx.rng.uniform(REACH_LOW + [0.05, 0.2, 0.1], REACH_HIGH - [0.05, 0.1, 0.05])
        yield from ctx.hand.move_to(goal, _speed(ctx), tol=0.03, max_s=3.0)
