"""The operator's non-task behaviours with the block in the hand: put it down, drop it into the drawer,
stand it on its end. They are built on the solvers' motion library (``Mover``, ``common.travel``); the task
skills themselves are the canonical solvers (:mod:`.attempts`).

Each behaviour is a generator ``behaviour(ctx) -> Iterator[action]`` reading the live scene through
``ctx.scene`` and moving through ``ctx.mover``; every call draws its own parameters (speed, place point,
heights), as a person varies them.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

import numpy as np

from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.solvers.common import CLOSED, OPEN, TRAVEL_Z, travel, xyz
from lerobot_play.envs.playroom.solvers.motion import wrap_angle

if TYPE_CHECKING:
    from lerobot_play.operators.play_operator import OperatorContext

Motion = Iterator[np.ndarray]

SPEED_RANGE = (0.15, 0.42)
"""Range of the per-move peak speed (m/s), skewed towards the unhurried end."""
PLACE_RELEASE_ABOVE = 0.012
"""End-effector height above the lying block's rest height when letting go on the desk (m)."""
NEAR_DRAWER_X = (0.30, 0.36)
"""x range of a place next to the drawer's desk edge (m): within the sweepable part of the drawer."""
NEAR_DRAWER_Y = (-0.27, -0.2)
"""y range of a place next to the drawer's desk edge (m)."""
DRAWER_DROP_Z = -0.025
"""End-effector height when letting go of the block in the drawer (palm above the drawer walls) (m)."""
STAND_UP_Z = 0.10
"""End-effector height at which the held block is pitched upright (m)."""
STAND_UP_TURN_STEPS = 30
"""Control steps of the 90 degree wrist pitch (1 s)."""
STAND_UP_MAX_TURN_STEPS = 60
"""Most steps of pitching (twice the nominal) while the block's long axis is not yet vertical."""
STAND_UP_MIN_COS = 0.96
"""|cos| of the block's long axis vs. vertical needed before it is put down (the upright test is 0.94)."""
STAND_UP_RELEASE_ABOVE = 0.006
"""Gap between the standing block's underside and the desk when the fingers open (m)."""
STAND_UP_MAX_DROP = 0.015
"""The fingers only open when the pitched block's centre is at most this far above its standing height (m);
higher up (the arm could not lower it) the hand turns back holding it."""
STAND_UP_SETTLE_STEPS = 8
"""Steps the open hand waits for the stood-up block to settle before backing off."""
STAND_UP_RETREAT = 0.12
"""How far the hand backs off a block it has just stood up, before turning the wrist back (m)."""
STAND_UP_RETREAT_SPEED = 0.07
"""Peak speed of that back-off (m/s): slow, so the open pads slide off without dragging the block."""
STAND_UP_PALM_TO_BASE = 1.0
"""Chance that the pitch puts the palm on the robot's side of the block (the easier pose for the arm)."""


def draw_speed(rng: np.random.Generator, lo: float = SPEED_RANGE[0], hi: float = SPEED_RANGE[1]) -> float:
    """A per-move peak speed (m/s), skewed towards the unhurried end."""
    return lo + (hi - lo) * float(rng.beta(2.0, 3.0))


def release(ctx: OperatorContext, retreat: float = 0.08) -> Motion:
    """Open the fingers and move up out of the way."""
    m = ctx.mover
    yield from m.fingers(OPEN, rate=ctx.rng.uniform(0.06, 0.14))
    yield from m.move_to(m.ee + xyz(0, 0, retreat), draw_speed(ctx.rng), tol=0.02)


def place_on_desk(ctx: OperatorContext, near_drawer: bool = False) -> Motion:
    """Put the held block down flat somewhere in the play area (or next to the drawer) and let go."""
    rng = ctx.rng
    if near_drawer:
        x, y = rng.uniform(*NEAR_DRAWER_X), rng.uniform(*NEAR_DRAWER_Y)
    else:
        x, y = rng.uniform(*layout.BLOCK_PLAY_X), rng.uniform(*layout.BLOCK_PLAY_Y)
    yaw = float(np.clip(wrap_angle(ctx.mover.yaw + rng.uniform(-0.6, 0.6)), -np.pi / 2, np.pi / 2))
    point = xyz(x, y, layout.BLOCK_FLAT_Z + PLACE_RELEASE_ABOVE)
    yield from travel(ctx, point, draw_speed(rng), clear_z=rng.uniform(0.12, TRAVEL_Z), yaw=yaw, tol=0.01)
    yield from release(ctx)


def drop_into_drawer(ctx: OperatorContext) -> Motion:
    """Lower the held block into the open drawer, long axis along x (the fingers close along y, yaw 0): the
    pose the grasp_lift solver takes it out of."""
    rng = ctx.rng
    x = layout.DRAWER_HANDLE_X + rng.uniform(-0.015, 0.015)
    y = float(np.mean(layout.DRAWER_INNER_Y_CLOSED)) - ctx.scene.drawer + rng.uniform(-0.01, 0.01)
    yield from travel(ctx, xyz(x, y, DRAWER_DROP_Z), draw_speed(rng), clear_z=0.16, yaw=0.0, tol=0.012)
    yield from release(ctx, retreat=0.14)


def stand_up(ctx: OperatorContext) -> Motion:
    """Stand the held (lying) block on its end: pitch the wrist 90 degrees about the finger closing axis
    (the block's long axis turns vertical), lower it onto the desk, let go, back off and turn back.

    The pitch usually puts the palm on the robot's side of the block (the arm does not reach over it);
    when the block does not end up vertical, or the arm cannot lower it to the desk, the hand turns back
    still holding it.
    """
    m, rng = ctx.mover, ctx.rng
    closing = np.array([-np.sin(m.yaw), np.cos(m.yaw), 0.0])
    palm_side = np.cross(closing, [0.0, 0.0, 1.0])  # the palm ends up on +sign * palm_side
    towards_base = 1.0 if float(palm_side[:2] @ -m.ee[:2]) > 0.0 else -1.0
    sign = towards_base if rng.random() < STAND_UP_PALM_TO_BASE else -towards_base
    yield from m.move_to(xyz(m.ee[0], m.ee[1], STAND_UP_Z), draw_speed(rng), tol=0.02)
    m.levelling = False  # keep the wrist pitched until the block is let go and the hand is clear
    try:
        increment = sign * closing * (np.pi / 2) / STAND_UP_TURN_STEPS
        yield from m.tilt(increment * STAND_UP_TURN_STEPS, STAND_UP_TURN_STEPS)
        turned = STAND_UP_TURN_STEPS
        while ctx.scene.block_long_axis_up() < STAND_UP_MIN_COS and turned < STAND_UP_MAX_TURN_STEPS:
            yield m.emit(np.zeros(3), d_rot=increment)  # the wrist lagged (leashed target): keep turning
            turned += 1
        ee_above_centre = float(m.ee[2] - ctx.scene.block_pos[2])  # the grasp point, now along the long axis
        release_z = layout.BLOCK_UPRIGHT_Z + ee_above_centre + STAND_UP_RELEASE_ABOVE
        yield from m.move_to(xyz(m.ee[0], m.ee[1], release_z), 0.1, tol=0.006, max_steps=75)
        upright = ctx.scene.block_long_axis_up() >= STAND_UP_MIN_COS
        lowered = upright and float(ctx.scene.block_pos[2]) < layout.BLOCK_UPRIGHT_Z + STAND_UP_MAX_DROP
        if lowered:
            yield from m.fingers(layout.FINGER_RANGE[1])
            yield from m.hold(STAND_UP_SETTLE_STEPS)
            fingertips = -m.rot_now[:, 2]  # where the fingers point (world frame; home points them down)
            pull_out = -fingertips[:2] / max(float(np.linalg.norm(fingertips[:2])), 1e-6)
            back = m.ee + STAND_UP_RETREAT * np.append(pull_out, 0.0)
            yield from m.move_to(
                xyz(back[0], back[1], m.ee[2]), STAND_UP_RETREAT_SPEED, tol=0.02, max_steps=90
            )
            yield from m.move_to(xyz(back[0], back[1], m.ee[2] + 0.06), 0.12, tol=0.02, max_steps=60)
        yield from m.tilt(-increment * turned, turned)
    finally:
        m.levelling = True
    m.yaw = m.ee_yaw
    yield from m.move_to(
        xyz(m.ee[0], m.ee[1], TRAVEL_Z), draw_speed(rng), tol=0.03, fingers=CLOSED if lowered else None
    )
