"""Gamepad sticks and buttons -> the 8-D delta action (pure logic, testable without a device).

The default :class:`GamepadLayout` is SDL2's joystick numbering of an Xbox-style pad, which is what
pygame 2 reports for Xbox, Logitech F310 (X mode) and most PlayStation pads under Linux and Windows. Other
pads number their axes differently: pass your own layout (``pygame``'s ``joystick`` example prints them).

=============================  ==========================================
control                        effect
=============================  ==========================================
left stick up / down           end effector +x / -x (towards / away from the cabinet)
left stick left / right        +y / -y (robot's left / right)
right stick up / down          +z / -z
right stick left / right       yaw + / - (about world z)
A (button 0)                   toggle gripper open / closed
Start (button 7)               end the episode and save it
Back (button 6)                discard the episode in progress
=============================  ==========================================

Stick deflection is proportional: full deflection moves at the keyboard's :data:`~.teleop_command.LINEAR_SPEED`
and :data:`~.teleop_command.YAW_SPEED`; deflections inside the dead zone (stick drift) move nothing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.teleoperators.teleop_command import LINEAR_SPEED, YAW_SPEED, TeleopCommand, finger_action

DEADZONE = 0.15
"""Stick deflection (of 1) below which an axis reads as centred."""


@dataclass(frozen=True)
class GamepadLayout:
    """Which axis and button index does what (SDL2 joystick numbering of an Xbox-style pad by default).

    Stick axes read -1 at up/left and +1 at down/right, as SDL reports them.
    """

    left_x: int = 0
    left_y: int = 1
    right_x: int = 3
    right_y: int = 4
    gripper_button: int = 0
    discard_button: int = 6
    save_button: int = 7

    @property
    def num_axes(self) -> int:
        """Axes a pad must have for this layout."""
        return max(self.left_x, self.left_y, self.right_x, self.right_y) + 1

    @property
    def num_buttons(self) -> int:
        """Buttons a pad must have for this layout."""
        return max(self.gripper_button, self.discard_button, self.save_button) + 1


def apply_deadzone(value: float, deadzone: float = DEADZONE) -> float:
    """``value`` in [-1, 1] with the dead zone removed and the rest rescaled to [-1, 1] (continuous)."""
    magnitude = abs(value)
    if magnitude <= deadzone:
        return 0.0
    return float(np.sign(value) * min(1.0, (magnitude - deadzone) / (1.0 - deadzone)))


@dataclass
class GamepadCommand(TeleopCommand):
    """Turns polled gamepad readings into per-step actions.

    Call :meth:`update` with the pad's axes and buttons once per control step, then :meth:`action`.
    Buttons act on their press (a held button toggles the gripper once).

    Args:
        fps: control rate (Hz).
        layout: axis and button indices.
        deadzone: stick dead zone (0..1).
    """

    fps: int = F.FPS
    layout: GamepadLayout = field(default_factory=GamepadLayout)
    deadzone: float = DEADZONE
    _sticks: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    _held: frozenset[int] = frozenset()

    def __post_init__(self) -> None:
        if not 0.0 <= self.deadzone < 1.0:
            raise ValueError(f"deadzone={self.deadzone}: expected 0 <= deadzone < 1")

    def update(self, axes: Sequence[float], buttons: Sequence[bool]) -> None:
        """Register one reading of the pad (all axes in [-1, 1], all buttons as pressed or not)."""
        lay = self.layout
        if len(axes) < lay.num_axes or len(buttons) < lay.num_buttons:
            raise ValueError(
                f"gamepad reading: the layout needs {lay.num_axes} axes and {lay.num_buttons} buttons, "
                f"got {len(axes)} axes and {len(buttons)} buttons"
            )
        lx, ly, rx, ry = (
            apply_deadzone(float(axes[i]), self.deadzone)
            for i in (lay.left_x, lay.left_y, lay.right_x, lay.right_y)
        )
        self._sticks = (lx, ly, rx, ry)
        held = frozenset(i for i, pressed in enumerate(buttons) if pressed)
        pressed_now = held - self._held
        self._held = held
        if lay.gripper_button in pressed_now:
            self.gripper_open = not self.gripper_open
        if lay.save_button in pressed_now:
            self.save_requested = True
        if lay.discard_button in pressed_now:
            self.discard_requested = True

    def action(self, now: float, fingers: np.ndarray) -> np.ndarray:
        """The action for the current control step (``now`` is unused: the pad is polled every step).

        Args:
            now: time (s); kept so that the viewer loop drives the keyboard and the pad alike.
            fingers: current finger openings (2,), from ``observation.state``.
        """
        del now
        lx, ly, rx, ry = self._sticks
        action = np.zeros(F.ACTION_DIM, dtype=np.float32)
        action[0] = -ly * LINEAR_SPEED / self.fps  # stick up (-1) = +x
        action[1] = -lx * LINEAR_SPEED / self.fps  # stick left (-1) = +y
        action[2] = -ry * LINEAR_SPEED / self.fps
        action[5] = -rx * YAW_SPEED / self.fps
        action[6:8] = finger_action(self.gripper_open, fingers)
        return np.clip(action, F.ACTION_LOW, F.ACTION_HIGH)
