"""The operator's task skills: scripted, randomised attempts at the Playroom's manipulations.

Each skill is a generator ``skill(ctx) -> Iterator[action]`` built from :class:`~.motion.Hand` primitives
and the named scene geometry of :mod:`lerobot_play.envs.playroom.layout`; it reads the live scene through
``ctx.scene`` (a :class:`SceneState`, refreshed every step). Every attempt draws its own parameters
(speed, approach offsets, grasp point, how far to open, press depth), and attempts can fail (a shallow
press, a missed grasp): the operator then retries or moves on, as a person does.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

import numpy as np

from lerobot_play.envs.playroom import layout
from lerobot_play.operators.motion import wrap_angle

if TYPE_CHECKING:
    from lerobot_play.operators.play_operator import OperatorContext

FINGERTIP_BELOW_EE = 0.015
"""The finger pads reach this far below the end-effector point when pointing down (m; assets/arm.xml)."""
TRAVEL_Z = 0.22
"""Height for moves across the desk (m): clears the buttons, the cabinet top and the door."""
SHELF_TRAVEL_Z = 0.30
"""Height for moves into or out of the shelf cubby (its walls top out at 0.23 m) (m)."""
OPEN = 0.038
"""Finger opening for grasping (m, each finger; the block is 0.05 m wide)."""
CLOSED = 0.0
"""Closed fingers (m)."""
HOLD_WIDTH = (0.03, 0.07)
"""Sum of the finger openings when squeezing the 0.05 m block (m)."""

DOOR_PUSH_BELOW_TOP = 0.045
"""End-effector height below the door handle's top when pushing it: the pads press the bar's upper part,
the palm stays above the handle's upper post (m)."""
STAND_UP_RETREAT = 0.12
"""How far the hand backs off a block it has just stood up, before turning the wrist back (m)."""
HOOK_BELOW_BAR = 0.008
"""End-effector height below the drawer handle bar's centre when hooked: the pads cover the bar and the
top of the front panel, so pushing does not ride over the panel (m)."""
DRAWER_DROP_Z = -0.025
"""End-effector height when letting go of the block in the drawer (palm above the drawer walls) (m)."""

Motion = Iterator[np.ndarray]


def _speed(ctx: OperatorContext, lo: float = 0.15, hi: float = 0.42) -> float:
    """A per-attempt peak speed (m/s), skewed towards the unhurried end."""
    return lo + (hi - lo) * ctx.rng.beta(2.0, 3.0)


def _jitter(ctx: OperatorContext, scale: float, dim: int = 3) -> np.ndarray:
    return ctx.rng.normal(0.0, scale, dim)


def _xyz(x: float, y: float, z: float) -> np.ndarray:
    return np.array([x, y, z], dtype=np.float64)


def travel(ctx: OperatorContext, point: np.ndarray, speed: float, z: float = TRAVEL_Z, **kw) -> Motion:
    """Go up to ``z`` (if lower), across, and down to ``point``; ``kw`` goes to the final descent."""
    hand = ctx.hand
    if hand.ee[2] < z - 0.03:
        yield from hand.move_to(_xyz(*hand.ee[:2], z), speed, tol=0.03)
    yield from hand.move_to(_xyz(point[0], point[1], max(z, point[2])), speed, tol=0.02, yaw=kw.get("yaw"))
    yield from hand.move_to(point, speed * 0.6, **kw)


def holding(ctx: OperatorContext) -> bool:
    """Whether the gripper holds the block: fingers squeezing (target inside the actual opening) on
    something as wide as the block, next to the grasp point."""
    s = ctx.scene
    near = float(np.linalg.norm(s.block_pos - s.ee_pos)) < 0.06
    squeezing = bool(np.all(ctx.hand.finger_target < s.fingers - 0.004))
    width = float(s.fingers.sum())
    return near and squeezing and HOLD_WIDTH[0] <= width <= HOLD_WIDTH[1]


def grasp_yaw(ctx: OperatorContext, turn: float = 0.0) -> float:
    """Gripper yaw that closes the fingers across a 0.05 m face of the block, nearest to the current yaw;
    with a planned in-hand ``turn`` (rad), the one that ends the turn nearest to yaw 0 (wrist range)."""
    r = ctx.scene.block_rotation()
    if ctx.scene.block_long_axis_up() > 0.7:  # upright: close across the local y (or z) faces
        axis = r[:2, 1] if np.hypot(*r[:2, 1]) > np.hypot(*r[:2, 2]) else r[:2, 2]
    else:  # flat or on a side: close across the horizontal short axis, perpendicular to the long axis
        long_axis = r[:2, 0]
        axis = np.array([-long_axis[1], long_axis[0]])
    base = float(np.arctan2(-axis[0], axis[1]))  # fingers close along (-sin yaw, cos yaw)
    candidates = [wrap_angle(base + k * np.pi) for k in (-1, 0, 1)]
    if turn:
        return min(candidates, key=lambda c: abs(c + turn))
    candidates = [c for c in candidates if abs(c) <= np.pi / 2 + 1e-6] or [wrap_angle(base)]
    return min(candidates, key=lambda c: abs(wrap_angle(c - ctx.hand.yaw)))


# ---------------------------------------------------------------------------------------------- buttons
def push_button(ctx: OperatorContext, index: int) -> Motion:
    """Press button ``index`` (0 red, 1 green, 2 blue) with closed fingers; sometimes too shallowly."""
    x, y = np.asarray(layout.BUTTON_XY[index]) + _jitter(ctx, 0.004, 2)
    depth = ctx.rng.uniform(0.010, 0.016) if ctx.rng.random() > 0.12 else ctx.rng.uniform(0.002, 0.006)
    top = layout.BUTTON_TOP_Z + FINGERTIP_BELOW_EE
    speed = _speed(ctx)
    yield from travel(ctx, _xyz(x, y, top + ctx.rng.uniform(0.03, 0.07)), speed, z=0.14, fingers=CLOSED)
    yield from ctx.hand.move_to(_xyz(x, y, top - depth), speed * 0.5, max_s=1.2, tol=0.003)
    yield from ctx.hand.hold(ctx.rng.uniform(0.05, 0.3), press=_xyz(x, y, top - depth))
    yield from ctx.hand.move_to(_xyz(x, y, top + ctx.rng.uniform(0.04, 0.12)), speed, tol=0.02)


# ---------------------------------------------------------------------------------------------- drawer
def _drawer_hook(ctx: OperatorContext) -> np.ndarray:
    y = layout.DRAWER_HOOK_Y_CLOSED - ctx.scene.drawer
    return _xyz(
        layout.DRAWER_HANDLE_X + ctx.rng.uniform(-0.015, 0.015), y, layout.DRAWER_HANDLE_Z - HOOK_BELOW_BAR
    )


def move_drawer(ctx: OperatorContext, opening: float) -> Motion:
    """Hook the closed fingers behind the drawer handle and slide the drawer to ``opening`` (m)."""
    hook = _drawer_hook(ctx)
    speed = _speed(ctx)
    yield from travel(ctx, hook + _xyz(0, 0, 0.10), speed, z=0.16, fingers=CLOSED)
    yield from ctx.hand.move_to(hook, speed * 0.5, max_s=2.0, tol=0.008)
    goal_y = layout.DRAWER_HOOK_Y_CLOSED - opening
    # pulling leans on the bar (the bar is further out than the hook point), pushing on the panel
    lean = -0.008 if opening > ctx.scene.drawer else 0.008
    yield from ctx.hand.move_to(_xyz(hook[0], goal_y + lean, hook[2]), ctx.rng.uniform(0.06, 0.16), max_s=3.5)
    yield from ctx.hand.move_to(_xyz(hook[0], ctx.hand.ee[1], 0.12), speed, tol=0.02)


def _mostly(ctx: OperatorContext, full: float, partial: tuple[float, float], p_full: float = 0.7) -> float:
    """``full`` with probability ``p_full``, else a partial amount drawn from ``partial``."""
    return full if ctx.rng.random() < p_full else float(ctx.rng.uniform(*partial))


def open_drawer(ctx: OperatorContext) -> Motion:
    """Pull the drawer open, usually all the way, sometimes only part way."""
    yield from move_drawer(ctx, _mostly(ctx, layout.DRAWER_TRAVEL, (0.05, layout.DRAWER_TRAVEL)))


def close_drawer(ctx: OperatorContext) -> Motion:
    """Push the drawer closed (sometimes not quite)."""
    yield from move_drawer(ctx, _mostly(ctx, 0.0, (0.0, 0.05), p_full=0.8))


# ---------------------------------------------------------------------------------------------- door
def move_door(ctx: OperatorContext, position: float) -> Motion:
    """Push the sliding door's handle sideways with closed fingers until the door is at ``position``."""
    handle_y = layout.DOOR_HANDLE_Y_CLOSED - ctx.scene.door
    side = 1.0 if position > ctx.scene.door else -1.0  # opening moves the door to -y: push from +y
    offset = side * ctx.rng.uniform(0.028, 0.04)
    z = layout.DOOR_HANDLE_Z[1] - DOOR_PUSH_BELOW_TOP + ctx.rng.uniform(-0.005, 0.008)
    x = layout.DOOR_HANDLE_X + ctx.rng.uniform(-0.006, 0.004)
    speed = _speed(ctx)
    yield from travel(ctx, _xyz(x, handle_y + offset, z), speed, z=0.2, fingers=CLOSED, tol=0.01)
    goal_y = layout.DOOR_HANDLE_Y_CLOSED - position + offset - side * 0.01
    yield from ctx.hand.move_to(_xyz(x, goal_y, z), ctx.rng.uniform(0.08, 0.2), max_s=4.0)
    yield from ctx.hand.move_to(_xyz(x - 0.08, ctx.hand.ee[1], z + 0.08), speed, tol=0.02)


def open_sliding(ctx: OperatorContext) -> Motion:
    """Slide the door to the right (open), usually all the way."""
    yield from move_door(ctx, _mostly(ctx, layout.DOOR_TRAVEL, (0.12, layout.DOOR_TRAVEL)))


def close_sliding(ctx: OperatorContext) -> Motion:
    """Slide the door back to the left (closed), usually all the way."""
    yield from move_door(ctx, _mostly(ctx, 0.0, (0.0, 0.08)))


# ---------------------------------------------------------------------------------------------- block
def grasp(ctx: OperatorContext, lift_to: float | None = None, turn: float = 0.0) -> Motion:
    """Pick the block up from wherever it lies (desk, drawer, shelf): align, descend, close, lift."""
    s = ctx.scene
    upright = s.block_long_axis_up() > 0.7
    along = s.block_rotation()[:, 0] * (0.0 if upright else ctx.rng.uniform(-0.02, 0.02))
    z_grip = s.block_pos[2] + (0.02 if upright else 0.004) + ctx.rng.uniform(-0.004, 0.006)
    point = _xyz(*(s.block_pos[:2] + along[:2] + _jitter(ctx, 0.004, 2)), z_grip)
    if s.block_pos[2] < layout.DESK_HEIGHT - 0.02:  # in the drawer: centre the palm between its walls
        point[0] = np.clip(point[0], layout.DRAWER_HANDLE_X - 0.01, layout.DRAWER_HANDLE_X + 0.01)
    yaw = grasp_yaw(ctx, turn)
    speed = _speed(ctx)
    clearance = SHELF_TRAVEL_Z if s.block_pos[2] > layout.CABINET_TOP_Z - 0.01 else TRAVEL_Z
    yield from travel(ctx, point + _xyz(0, 0, 0.08), speed, z=clearance, fingers=OPEN, yaw=yaw, tol=0.015)
    yield from ctx.hand.move_to(point, speed * 0.4, fingers=OPEN, yaw=yaw, tol=0.006, max_s=2.5)
    yield from ctx.hand.fingers(CLOSED, rate=ctx.rng.uniform(0.06, 0.12), settle_s=ctx.rng.uniform(0.1, 0.3))
    lift = lift_to if lift_to is not None else ctx.rng.uniform(0.12, 0.26)
    if clearance == SHELF_TRAVEL_Z:  # out of the cubby before anything else
        lift = SHELF_TRAVEL_Z
    yield from ctx.hand.move_to(_xyz(*ctx.hand.ee[:2], max(lift, point[2] + 0.1)), speed * 0.7, tol=0.02)


def release(ctx: OperatorContext, retreat: float = 0.08) -> Motion:
    """Open the fingers and move up out of the way."""
    yield from ctx.hand.fingers(OPEN, rate=ctx.rng.uniform(0.06, 0.14))
    yield from ctx.hand.move_to(ctx.hand.ee + _xyz(0, 0, retreat), _speed(ctx), tol=0.02)


def place_on_desk(ctx: OperatorContext, near_drawer: bool = False) -> Motion:
    """Put the held block down flat somewhere in the play area (or near the drawer edge) and let go."""
    if near_drawer:
        x, y = ctx.rng.uniform(0.22, 0.34), ctx.rng.uniform(-0.27, -0.2)
    else:
        x, y = ctx.rng.uniform(*layout.BLOCK_PLAY_X), ctx.rng.uniform(*layout.BLOCK_PLAY_Y)
    yaw = wrap_angle(ctx.hand.yaw + ctx.rng.uniform(-0.6, 0.6))
    yaw = float(np.clip(yaw, -np.pi / 2, np.pi / 2))
    speed = _speed(ctx)
    z = layout.BLOCK_FLAT_Z + 0.012
    yield from travel(
        ctx, _xyz(x, y, z), speed, z=ctx.rng.uniform(0.12, TRAVEL_Z), yaw=yaw, tol=0.01, max_s=3.0
    )
    yield from release(ctx)


def rotate_block(ctx: OperatorContext, direction: float) -> Motion:
    """Grasp the block, turn it about 90 degrees left (+1) or right (-1) about z, and put it down."""
    turn = direction * ctx.rng.uniform(1.45, 1.75)
    yield from grasp(ctx, lift_to=ctx.rng.uniform(0.07, 0.12), turn=turn)
    if not holding(ctx):
        return
    goal = ctx.hand.yaw + turn
    yield from ctx.hand.rotate_to(goal, rate=ctx.rng.uniform(0.8, 1.6))
    yield from ctx.hand.move_to(_xyz(*ctx.hand.ee[:2], layout.BLOCK_FLAT_Z + 0.012), 0.1, tol=0.01, max_s=2.0)
    yield from release(ctx)


def put_into_shelf(ctx: OperatorContext) -> Motion:
    """Carry the held block over the shelf cubby, lower it in and let go."""
    x = ctx.rng.uniform(0.61, 0.68)
    y = ctx.rng.uniform(0.09, 0.21)
    speed = _speed(ctx)
    yield from travel(
        ctx, _xyz(x, y, layout.CABINET_TOP_Z + 0.04), speed, z=SHELF_TRAVEL_Z, tol=0.012, max_s=3.0
    )
    yield from release(ctx, retreat=0.16)


def drop_into_drawer(ctx: OperatorContext) -> Motion:
    """Lower the held block into the open drawer, long axis along y (so it can be grasped there again)."""
    x = layout.DRAWER_HANDLE_X + ctx.rng.uniform(-0.008, 0.008)
    y = float(np.mean(layout.DRAWER_INNER_Y_CLOSED)) - ctx.scene.drawer + ctx.rng.uniform(-0.01, 0.01)
    yaw = min((np.pi / 2, -np.pi / 2), key=lambda c: abs(wrap_angle(c - ctx.hand.yaw)))
    yield from travel(ctx, _xyz(x, y, DRAWER_DROP_Z), _speed(ctx), z=0.16, yaw=yaw, tol=0.012, max_s=3.0)
    yield from release(ctx, retreat=0.14)


def stand_up(ctx: OperatorContext) -> Motion:
    """Stand the held (flat) block on its end: pitch the wrist 90 degrees, lower it, let go, back off."""
    hand = ctx.hand
    axis = np.array([-np.sin(hand.yaw), np.cos(hand.yaw), 0.0])  # the finger closing axis
    sign = ctx.rng.choice([-1.0, 1.0])
    yield from hand.move_to(_xyz(*hand.ee[:2], 0.16), _speed(ctx), tol=0.02)
    for _ in range(30):  # 90 degrees in 1 s about the closing axis (the long axis turns vertical)
        yield hand.emit_rotation(sign * axis * (np.pi / 2) / 30)
    hand.orientation_override = hand.target_rot.copy()  # keep the wrist pitched while lowering
    yield from hand.move_to(_xyz(*hand.ee[:2], layout.BLOCK_UPRIGHT_Z + 0.01), 0.1, tol=0.01, max_s=2.5)
    yield from hand.fingers(OPEN)
    # the fingers now point along -sign (axis x z): back off the other way, then up, before turning back
    back = hand.ee + STAND_UP_RETREAT * sign * np.cross(axis, [0.0, 0.0, 1.0])
    yield from hand.move_to(_xyz(back[0], back[1], hand.ee[2]), 0.12, tol=0.02, max_s=2.0)
    yield from hand.move_to(_xyz(back[0], back[1], hand.ee[2] + 0.06), 0.12, tol=0.02, max_s=2.0)
    hand.orientation_override = None
    for _ in range(30):
        yield hand.emit_rotation(-sign * axis * (np.pi / 2) / 30)
    hand.resync_yaw()
    yield from hand.move_to(_xyz(*hand.ee[:2], TRAVEL_Z), _speed(ctx), tol=0.03)


def push_block(ctx: OperatorContext, direction: np.ndarray, distance: float, height: float) -> Motion:
    """Push the block along the desk direction ``direction`` (unit 2-vector) with closed fingers."""
    s = ctx.scene
    d = np.asarray(direction, dtype=np.float64) / np.linalg.norm(direction)
    extent = 0.075  # block half diagonal plus the finger pad
    start = s.block_pos[:2] - d * (extent + ctx.rng.uniform(0.0, 0.03)) + _jitter(ctx, 0.008, 2)
    z = height
    speed = _speed(ctx)  # closed fingers push the same at any yaw: keep the wrist as it is
    yield from travel(ctx, _xyz(*start, z), speed, z=0.14, fingers=CLOSED, tol=0.01, max_s=3.0)
    end = start + d * (distance + extent)
    yield from ctx.hand.move_to(_xyz(*end, z), ctx.rng.uniform(0.08, 0.22), max_s=3.0)
    yield from ctx.hand.move_to(ctx.hand.ee - _xyz(*(d * 0.04), -0.1), speed, tol=0.02)


def sweep_sideways(ctx: OperatorContext, direction: float) -> Motion:
    """Push the block left (+1, +y) or right (-1, -y) along the desk without grasping."""
    dist = ctx.rng.uniform(0.08, 0.18)
    yield from push_block(ctx, np.array([0.0, direction]), dist, FINGERTIP_BELOW_EE + 0.012)


def sweep_into_drawer(ctx: OperatorContext) -> Motion:
    """Push the block off the desk's right edge into the open drawer."""
    dist = ctx.scene.block_pos[1] - layout.DESK_Y[0] + 0.07
    yield from push_block(ctx, np.array([0.0, -1.0]), dist, FINGERTIP_BELOW_EE + 0.012)


def knock_over(ctx: OperatorContext) -> Motion:
    """Push a standing block over from a random side, high up on it."""
    angle = ctx.rng.uniform(-np.pi, np.pi)
    yield from push_block(
        ctx, np.array([np.cos(angle), np.sin(angle)]), 0.06, layout.BLOCK_UPRIGHT_Z + FINGERTIP_BELOW_EE
    )
