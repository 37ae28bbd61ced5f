"""Gripper geometry and the few skills several task families share (travel, grasp yaw, holding test).

Numbers describe ``assets/arm.xml``'s gripper with the hand pointing down (the home orientation): the
end-effector point ``gripper/ee`` sits between the finger pads, 1.5 cm above their tips.
"""

from __future__ import annotations

import numpy as np

from lerobot_play.envs.playroom.solvers.base import SkillContext
from lerobot_play.envs.playroom.solvers.motion import YAW_TOL, Motion, wrap_angle
from lerobot_play.envs.playroom.state import SceneState

PALM_ABOVE_EE = 0.09
"""The palm's lower face is this far above the end-effector point (m)."""
PAD_THICKNESS = 0.01
"""Thickness of one finger pad along the closing axis (m); closed fingers are 2 pads thick."""
PALM_HALF_LENGTH = 0.065
"""Half length of the palm along the closing axis (m)."""
PALM_HALF_WIDTH = 0.025
"""Half width of the palm across the closing axis (m)."""
PAD_WIDTH = 0.024
"""Width of a finger pad across the closing axis (m)."""
TRAVEL_Z = 0.20
"""End-effector height for moves across the desk: clears an upright block, the buttons and the door (m)."""
OPEN = 0.038
"""Finger opening for grasping on the desk (m per finger; the block is 0.05 m wide)."""
CLOSED = 0.0
"""Closed fingers (m)."""
HOLD_SUM = (0.035, 0.065)
"""Sum of the finger openings when squeezing the 0.05 m block (m), as in the task predicates."""
MAX_YAW = np.pi - 0.15
"""Largest gripper yaw magnitude a solver commands (rad): keeps clear of the +-pi wrap of the yaw reading."""
HOLD_DISTANCE = 0.05
"""End-effector to block-centre distance within which the block counts as in the hand (m)."""


def xyz(x: float, y: float, z: float) -> np.ndarray:
    """A float64 3-vector."""
    return np.array([x, y, z], dtype=np.float64)


def hand_half_extent_x(yaw: float, opening: float) -> float:
    """Half extent along world x of the hand pointing down (palm and pads) at gripper ``yaw`` with both
    fingers at ``opening`` (m); the hand closes along (-sin yaw, cos yaw)."""
    c, s = abs(float(np.cos(yaw))), abs(float(np.sin(yaw)))
    palm = PALM_HALF_LENGTH * s + PALM_HALF_WIDTH * c
    pads = (opening + PAD_THICKNESS) * s + 0.5 * PAD_WIDTH * c
    return max(palm, pads)


def travel(
    solver: SkillContext,
    point: np.ndarray,
    speed: float,
    *,
    clear_z: float = TRAVEL_Z,
    yaw: float | None = None,
    fingers: float | None = None,
    descent_speed: float | None = None,
    tol: float = 0.01,
    yaw_tol: float = YAW_TOL,
) -> Motion:
    """Go up to ``clear_z`` (if lower), across, then down to ``point``; yaw and fingers move on the way."""
    m = solver.mover
    point = np.asarray(point, dtype=np.float64)
    high = max(clear_z, float(point[2]))
    if m.ee[2] < high - 0.03 and float(np.linalg.norm(point[:2] - m.ee[:2])) > 0.03:
        yield from m.move_to(
            xyz(m.ee[0], m.ee[1], high), speed, tol=0.025, fingers=fingers, yaw=yaw, yaw_tol=yaw_tol
        )
    if float(np.linalg.norm(point[:2] - m.ee[:2])) > 0.01:
        yield from m.move_to(
            xyz(point[0], point[1], high), speed, tol=0.015, fingers=fingers, yaw=yaw, yaw_tol=yaw_tol
        )
    reached = yield from m.move_to(
        point, descent_speed or 0.6 * speed, tol=tol, fingers=fingers, yaw=yaw, yaw_tol=yaw_tol, max_steps=90
    )
    return reached


def natural_yaw(at_xy: np.ndarray) -> float:
    """The gripper yaw (rad, relative to home) that keeps the wrist joint near the middle of its range at
    the desk point ``at_xy``: the base turns by ~atan2(y, x) there, and yaw ~ base turn - wrist angle."""
    return float(np.arctan2(at_xy[1], at_xy[0]))


def closing_yaw(axis_xy: np.ndarray, at_xy: np.ndarray) -> float:
    """Gripper yaw (rad) whose fingers close along the desk direction ``axis_xy`` (the fingers close along
    (-sin yaw, cos yaw)), of the two symmetric choices the one nearest :func:`natural_yaw` at ``at_xy``."""
    base = float(np.arctan2(-axis_xy[0], axis_xy[1]))
    preferred = natural_yaw(at_xy)
    candidates = [wrap_angle(base + k * np.pi) for k in (-1, 0, 1)]
    candidates = [c for c in candidates if abs(c) <= MAX_YAW] or [wrap_angle(base)]
    return min(candidates, key=lambda c: abs(c - preferred))


def grasp_axis(scene: SceneState) -> np.ndarray:
    """The horizontal desk direction across a 0.05 m face of the block (what the fingers close along)."""
    r = scene.block_rotation()
    if scene.block_long_axis_up() > 0.7:  # standing: close across the more horizontal short axis
        axis = r[:2, 1] if np.hypot(*r[:2, 1]) > np.hypot(*r[:2, 2]) else r[:2, 2]
    else:  # lying: perpendicular to the long axis
        long_axis = r[:2, 0]
        axis = np.array([-long_axis[1], long_axis[0]])
    return axis / max(float(np.linalg.norm(axis)), 1e-9)


def holding(scene: SceneState) -> bool:
    """Whether the block is squeezed between the fingers (the predicates' "held" test)."""
    near = float(np.linalg.norm(scene.ee_pos - scene.block_pos)) < HOLD_DISTANCE
    return near and HOLD_SUM[0] <= float(scene.fingers.sum()) <= HOLD_SUM[1]


def retreat_up(solver: SkillContext, z: float, speed: float, fingers: float | None = None) -> Motion:
    """Move straight up to height ``z`` (m)."""
    m = solver.mover
    return (yield from m.move_to(xyz(m.ee[0], m.ee[1], z), speed, tol=0.02, fingers=fingers))
