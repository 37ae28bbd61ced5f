"""Key presses in a MuJoCo viewer window -> the 8-D delta action (pure logic, testable without a display).

``mujoco.viewer.launch_passive(..., key_callback=...)`` reports key *presses* (GLFW key codes, including
auto-repeat while a key is held) but no releases. So a press starts motion along one axis for
:data:`HOLD_S` seconds and each auto-repeat extends it: holding a key gives continuous motion, letting go
stops it within ``HOLD_S``. The gripper key toggles open/closed, and the fingers move there at their rate
limit. Letter keys are avoided because the viewer uses them to toggle rendering flags.

=====================  ==========================================
key (numpad / other)   effect
=====================  ==========================================
8 / Up,    2 / Down    end effector +x / -x (towards / away from the cabinet)
4 / Left,  6 / Right   +y / -y (robot's left / right)
9 / PgUp,  3 / PgDn    +z / -z
7 / Home,  1 / End     yaw +/- (about world z)
5 / Insert             toggle gripper open / closed
Enter (either)         end the episode and save it
. / Delete             discard the episode in progress
=====================  ==========================================
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.teleoperators.teleop_command import (  # noqa: F401  (FINGER_OPEN: part of this API)
    FINGER_OPEN,
    LINEAR_SPEED,
    YAW_SPEED,
    TeleopCommand,
    finger_action,
)

HOLD_S = 0.35
"""How long one key press keeps moving (s); longer than the 33 ms OS auto-repeat period."""

# GLFW key codes (glfw3.h).
_KP = {d: 320 + d for d in range(10)}
KEY_KP_DECIMAL, KEY_KP_ENTER, KEY_ENTER = 330, 335, 257
KEY_INSERT, KEY_DELETE, KEY_RIGHT, KEY_LEFT, KEY_DOWN, KEY_UP = 260, 261, 262, 263, 264, 265
KEY_PAGE_UP, KEY_PAGE_DOWN, KEY_HOME, KEY_END = 266, 267, 268, 269

# key -> (action index, sign)
_AXIS_KEYS: dict[int, tuple[int, float]] = {
    _KP[8]: (0, 1.0),
    KEY_UP: (0, 1.0),
    _KP[2]: (0, -1.0),
    KEY_DOWN: (0, -1.0),
    _KP[4]: (1, 1.0),
    KEY_LEFT: (1, 1.0),
    _KP[6]: (1, -1.0),
    KEY_RIGHT: (1, -1.0),
    _KP[9]: (2, 1.0),
    KEY_PAGE_UP: (2, 1.0),
    _KP[3]: (2, -1.0),
    KEY_PAGE_DOWN: (2, -1.0),
    _KP[7]: (5, 1.0),
    KEY_HOME: (5, 1.0),
    _KP[1]: (5, -1.0),
    KEY_END: (5, -1.0),
}
_GRIPPER_KEYS = frozenset({_KP[5], KEY_INSERT})
_SAVE_KEYS = frozenset({KEY_ENTER, KEY_KP_ENTER})
_DISCARD_KEYS = frozenset({KEY_KP_DECIMAL, KEY_DELETE})


@dataclass
class KeyboardCommand(TeleopCommand):
    """Turns timestamped key presses into per-step actions.

    Args:
        fps: control rate (Hz).
        hold_s: motion time granted by one press or auto-repeat (s).
    """

    fps: int = F.FPS
    hold_s: float = HOLD_S
    _until: dict[int, tuple[float, float]] = field(default_factory=dict)  # axis -> (sign, expiry time)

    def on_key(self, keycode: int, now: float) -> None:
        """Register one key press (or auto-repeat) at time ``now`` (s, any monotonic clock)."""
        if keycode in _AXIS_KEYS:
            axis, sign = _AXIS_KEYS[keycode]
            self._until[axis] = (sign, now + self.hold_s)
        elif keycode in _GRIPPER_KEYS:
            self.gripper_open = not self.gripper_open
        elif keycode in _SAVE_KEYS:
            self.save_requested = True
        elif keycode in _DISCARD_KEYS:
            self.discard_requested = True

    def action(self, now: float, fingers: np.ndarray) -> np.ndarray:
        """The action for the control step starting at ``now``.

        Args:
            now: current time on the clock used for :meth:`on_key` (s).
            fingers: current finger openings (2,), from ``observation.state``.
        """
        action = np.zeros(F.ACTION_DIM, dtype=np.float32)
        for axis, (sign, expiry) in list(self._until.items()):
            if now >= expiry:
                del self._until[axis]
                continue
            speed = YAW_SPEED if axis >= 3 else LINEAR_SPEED
            action[axis] = sign * speed / self.fps
        action[6:8] = finger_action(self.gripper_open, fingers)
        return np.clip(action, F.ACTION_LOW, F.ACTION_HIGH)
