"""Rotate solvers: grasp the lying block, lift it a little, turn it about z, put it down and let go.

The grasp yaw is chosen among the two symmetric grasps so that the wrist turns through the middle of its
range; the turn is closed-loop on the block's observed heading (it continues if the block slipped).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator

import numpy as np

from lerobot_play.envs.playroom import layout, tasks
from lerobot_play.envs.playroom.solvers.base import ScriptedSolver
from lerobot_play.envs.playroom.solvers.common import OPEN, grasp_axis, natural_yaw, retreat_up, xyz
from lerobot_play.envs.playroom.solvers.grasping import FLAT_GRASP_ABOVE_CENTRE, GraspParams, grasp_block
from lerobot_play.envs.playroom.solvers.motion import Action, wrap_angle
from lerobot_play.envs.playroom.state import SceneState

ROTATE_LIFT = 0.025
"""How far the block is lifted off the desk while it is turned (m)."""
EXTRA_TURN = 0.6
"""Largest extra gripper turn when the block lagged behind the gripper (rad)."""
PLACE_ABOVE = 0.004
"""End-effector height over the grasp height when putting the block down (m)."""


@dataclasses.dataclass(frozen=True)
class RotateParams(GraspParams):
    """Parameters of a turn.

    Attributes:
        turn: how far to turn the block (rad, magnitude; the task counts 60-150 degrees).
        turn_rate: gripper yaw rate while turning (rad/s).
    """

    turn: float = math.pi / 2
    turn_rate: float = 2.0

    @classmethod
    def _sample_fields(cls, rng: np.random.Generator) -> dict:
        return super()._sample_fields(rng) | {
            "turn": float(rng.uniform(1.4, 2.0)),
            "turn_rate": float(rng.uniform(1.2, 2.4)),
        }

    def __post_init__(self) -> None:
        super().__post_init__()
        lo, hi = tasks.ROTATE_RANGE
        if not (lo + 0.1 <= self.turn <= hi - 0.1):
            raise ValueError(f"turn: expected {lo + 0.1:.2f}..{hi - 0.1:.2f} rad, got {self.turn!r}")


def yaw_change(start: SceneState, now: SceneState) -> float:
    """Signed change of the block's heading (rad), as the rotate predicates measure it."""
    a, b = start.block_yaw_axis(), now.block_yaw_axis()
    return math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])


class _RotateSolver(ScriptedSolver):
    Params = RotateParams
    params: RotateParams
    sign: float = 1.0

    def script(self) -> Iterator[Action]:
        p: RotateParams = self.params
        m, s = self.mover, self.scene
        turn = self.sign * p.turn
        axis = grasp_axis(s)
        base = float(np.arctan2(-axis[0], axis[1]))
        centre = natural_yaw(s.block_pos[:2]) - 0.5 * turn  # turn through the middle of the wrist range
        yaw = min((wrap_angle(base + k * math.pi) for k in (-1, 0, 1)), key=lambda c: abs(c - centre))
        grasp_z = s.block_pos[2] + FLAT_GRASP_ABOVE_CENTRE + p.height
        if not (yield from grasp_block(self, p, lift_z=grasp_z + ROTATE_LIFT, yaw=yaw)):
            return
        start = self.start
        yield from m.turn_to(wrap_angle(m.yaw + turn), rate=p.turn_rate)
        extra = 0.0
        while self.sign * yaw_change(start, self.scene) < p.turn - 0.15 and extra < EXTRA_TURN:
            extra += 0.1
            yield from m.turn_to(wrap_angle(m.yaw + self.sign * 0.1), rate=p.turn_rate, max_steps=10)
        yield from m.move_to(xyz(m.ee[0], m.ee[1], grasp_z + PLACE_ABOVE), 0.1, tol=0.004, max_steps=30)
        yield from m.fingers(OPEN, settle_steps=3)
        yield from retreat_up(self, layout.BLOCK_FLAT_Z + 0.12, p.speed)


class RotateLeftSolver(_RotateSolver):
    """Turn the lying block about 90 degrees counter-clockwise."""

    task = "rotate_left"
    sign = 1.0


class RotateRightSolver(_RotateSolver):
    """Turn the lying block about 90 degrees clockwise."""

    task = "rotate_right"
    sign = -1.0
