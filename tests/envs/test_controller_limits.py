"""The IK at a joint stop: a joint that the solution drives past its range stops there and the other joints
take over its share, instead of the whole step being clipped (``DeltaEEController._resolve_at_limits``).

Clip-only, a wrist bent to its stop with the orientation target beyond it left the rest of the error
uncorrected, and the hand wandered off with its leashed position target: in the operator-v6 seed-0 trace a
failed stand-up ended with the hand 1.16 m above the desk, and nothing succeeded for the last 26 of 32 minutes."""

from __future__ import annotations

import numpy as np

from lerobot_play.envs.playroom import controller as ctl_mod
from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.physics import PlayroomPhysics

WRIST_AT_STOP = np.array([0.41, 1.35, 1.29, -0.76, 1.93, 3.74, -1.86])
"""Arm joints after that failed stand-up (380 s into the trace): joint 6 at its upper stop (3.7425)."""
LEVELLING = [-0.028, 0.012, 0.0]
"""The rotation the operator kept commanding there to level the hand (rad per step)."""


def _controller_at(
    q: np.ndarray, clip_only: bool = False
) -> tuple[PlayroomPhysics, ctl_mod.DeltaEEController]:
    physics = PlayroomPhysics()
    physics.set_arm(q, np.array([0.038, 0.038]))
    physics.forward()
    controller = ctl_mod.DeltaEEController(physics)
    if clip_only:
        controller._resolve_at_limits = lambda q, dq, z: dq
    return physics, controller


def _action(rotation) -> np.ndarray:
    a = np.zeros(8, dtype=np.float32)
    a[3:6] = rotation
    return a


def test_a_step_that_clips_no_joint_never_re_solves(monkeypatch):
    """Away from the stops the step is the plain damped-least-squares one (bit-identical to before)."""
    physics, controller = _controller_at(layout.HOME_ARM_QPOS)

    def fail(q, dq, z):
        raise AssertionError("re-solved a step that clips nothing")

    monkeypatch.setattr(controller, "_resolve_at_limits", fail)
    for _ in range(30):
        controller.apply(_action([0.01, -0.01, 0.02]))
        physics.step()


def test_levelling_a_hand_at_the_wrist_stop_keeps_it_in_the_workspace():
    """Ten seconds of the operator's levelling command from the stuck pose: clip-only, the hand climbs out of
    the workspace and ends pointing up; re-solved, it stays inside and comes close to level."""
    ends = {}
    for clip_only in (True, False):
        physics, controller = _controller_at(WRIST_AT_STOP, clip_only)
        top = 0.0
        for _ in range(300):
            controller.apply(_action(LEVELLING))
            physics.step()
            top = max(top, float(physics.ee_pos()[2]))
        ends[clip_only] = top, float(physics.ee_xmat().reshape(3, 3)[2, 2])
    (top_clip, down_clip), (top_fix, down_fix) = ends[True], ends[False]
    assert top_clip > layout.WORKSPACE_HIGH[2] + 0.2 and down_clip > 0.0  # out of the box, fingers up
    assert top_fix < layout.WORKSPACE_HIGH[2] and down_fix < -0.7  # in the box, fingers down
