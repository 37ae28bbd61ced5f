"""What the keyboard and the gamepad commands share: speeds, the gripper toggle and episode requests.

A command turns a person's input into one 8-D delta action per control step (``action(now, fingers)``)
and reports "save" / "discard" requests (``pop_episode_event()``); the viewer loop
(:mod:`lerobot_play.teleoperators.viewer_teleop`) drives any of them the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LINEAR_SPEED = 0.15
"""End-effector speed at full command (a held key, a fully deflected stick) (m/s)."""

YAW_SPEED = 1.0
"""Yaw rate at full command (rad/s)."""

FINGER_OPEN = 0.04
"""Finger opening of the open gripper (m, each finger)."""


def finger_action(gripper_open: bool, fingers: np.ndarray) -> np.ndarray:
    """Finger deltas (2,) that head for the open or closed gripper (the env rate-limits them)."""
    target = FINGER_OPEN if gripper_open else 0.0
    return np.float32(target) - np.asarray(fingers, dtype=np.float32)


@dataclass
class TeleopCommand:
    """Gripper state and the episode requests a person makes (the base of every command)."""

    gripper_open: bool = True
    save_requested: bool = False
    discard_requested: bool = False

    def pop_episode_event(self) -> str | None:
        """``"save"``, ``"discard"`` or None; clears the request."""
        event = "save" if self.save_requested else "discard" if self.discard_requested else None
        self.save_requested = self.discard_requested = False
        return event
