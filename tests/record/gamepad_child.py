"""Child process of ``test_viewer_display.py``: ``lerobot-play record --operator=gamepad`` with a virtual pad.

SDL (inside pygame) can attach a virtual joystick (``SDL_JoystickAttachVirtual``) that pygame then lists
and reads like a real one; it exists only in the process that attaches it, so this script attaches one
(6 axes and 11 buttons, numbered as an Xbox pad's), moves its sticks and presses its buttons from a thread on a fixed
schedule, and runs the real ``record`` command in the main thread. The schedule ends by asking the viewer
window to close.

Usage: ``python gamepad_child.py OUTPUT_DIR`` with ``DISPLAY`` set.
"""

from __future__ import annotations

import ctypes
import glob
import os
import sys
import threading
import time
from pathlib import Path

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
sys.path.insert(0, str(Path(__file__).parent))

import pygame  # noqa: E402
import xdisplay  # noqa: E402

from lerobot_play.scripts import record  # noqa: E402
from lerobot_play.teleoperators.gamepad_mapping import GamepadLayout  # noqa: E402

AXES, BUTTONS = 6, 11
FULL = 32767
LAYOUT = GamepadLayout()


def _sdl() -> ctypes.CDLL:
    """pygame's own SDL2 library (the one its joystick module uses)."""
    libs = glob.glob(os.path.join(os.path.dirname(pygame.__file__), "..", "pygame.libs", "libSDL2-2*.so*"))
    sdl = ctypes.CDLL(libs[0] if libs else "libSDL2-2.0.so.0")
    sdl.SDL_JoystickAttachVirtual.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int]
    sdl.SDL_JoystickOpen.restype = ctypes.c_void_p
    sdl.SDL_JoystickSetVirtualAxis.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int16]
    sdl.SDL_JoystickSetVirtualButton.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_uint8]
    sdl.SDL_GetError.restype = ctypes.c_char_p
    return sdl


def _drive(sdl: ctypes.CDLL, joystick: int, display: str) -> None:
    def axis(index: int, value: int, seconds: float) -> None:
        sdl.SDL_JoystickSetVirtualAxis(joystick, index, value)
        time.sleep(seconds)
        sdl.SDL_JoystickSetVirtualAxis(joystick, index, 0)
        time.sleep(0.4)

    def button(index: int) -> None:
        sdl.SDL_JoystickSetVirtualButton(joystick, index, 1)
        time.sleep(0.25)
        sdl.SDL_JoystickSetVirtualButton(joystick, index, 0)
        time.sleep(0.4)

    window = xdisplay.wait_for_window(display, "MuJoCo")
    time.sleep(0.5)
    axis(LAYOUT.left_y, -FULL, 1.0)  # left stick up: +x
    button(LAYOUT.gripper_button)  # A: the gripper closes
    time.sleep(0.5)
    button(LAYOUT.save_button)  # Start: episode 0 saved
    axis(LAYOUT.right_y, -FULL, 0.6)  # right stick up: +z ...
    button(LAYOUT.discard_button)  # ... then Back: discarded
    axis(LAYOUT.left_x, -FULL, 1.0)  # left stick left: +y
    time.sleep(0.5)
    xdisplay.request_close(display, window)  # the window's close button: episode 1 saved


def main() -> None:
    out = sys.argv[1]
    pygame.display.init()
    pygame.joystick.init()
    sdl = _sdl()
    # SDL_JOYSTICK_TYPE_UNKNOWN: a plain joystick whose axes are numbered as set, like the raw numbering of an
    # Xbox pad that GamepadLayout assumes (the GAMECONTROLLER type numbers them as SDL's game-controller API
    # does, LX LY RX RY LT RT, and rests the triggers at -1)
    index = sdl.SDL_JoystickAttachVirtual(0, AXES, BUTTONS, 1)
    if index < 0:
        raise SystemExit(f"SDL_JoystickAttachVirtual failed: {sdl.SDL_GetError()!r}")
    joystick = sdl.SDL_JoystickOpen(index)
    threading.Thread(target=_drive, args=(sdl, joystick, os.environ["DISPLAY"]), daemon=True).start()
    record.main(["--operator=gamepad", f"--output_dir={out}", "--seed=0"])


if __name__ == "__main__":
    main()
