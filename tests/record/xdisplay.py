"""A real X display for viewer tests: Xvfb (a virtual X server with Mesa's software OpenGL), key events
sent to a window with xdotool, and the window manager's close request sent with libX11.

Xvfb, xdotool and Mesa's software OpenGL are Debian packages (``apt-get install xvfb xdotool
libgl1-mesa-dri``); ``.ci/run`` installs them. Tests that need them skip, naming what is missing, on a machine
without them.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import glob
import os
import select
import shutil
import subprocess
import time
from collections.abc import Iterator


def _mesa_software_gl() -> bool:
    """Whether Mesa's software OpenGL driver (what GLX on Xvfb renders with) and libX11 are installed."""
    drivers = glob.glob("/usr/lib/*/dri/swrast_dri.so") + glob.glob("/usr/lib*/dri/swrast_dri.so")
    return bool(drivers) and ctypes.util.find_library("X11") is not None


MISSING = [tool for tool in ("Xvfb", "xdotool") if shutil.which(tool) is None]
if not _mesa_software_gl():
    MISSING.append("Mesa's software OpenGL (swrast_dri.so) with libX11")
SKIP_REASON = f"needs {' and '.join(MISSING)} (Debian: apt-get install xvfb xdotool libgl1-mesa-dri; .ci/run installs them)"


@contextlib.contextmanager
def virtual_display(timeout_s: float = 30.0) -> Iterator[str]:
    """Start Xvfb on a free display number; yields the ``DISPLAY`` value (``:N``)."""
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
        pass_fds=(write_fd,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write_fd)
    try:
        ready, _, _ = select.select([read_fd], [], [], timeout_s)
        number = os.read(read_fd, 64).decode().strip() if ready else ""
        if not number:
            raise RuntimeError(f"Xvfb did not report a display within {timeout_s} s")
        yield f":{number}"
    finally:
        os.close(read_fd)
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()


def wait_for_window(display: str, name: str, timeout_s: float = 90.0) -> str:
    """The id of the first window whose title matches ``name``, once it exists."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        out = subprocess.run(
            ["xdotool", "search", "--name", name],
            env={**os.environ, "DISPLAY": display},
            capture_output=True,
            text=True,
        )
        if out.stdout.split():
            return out.stdout.split()[0]
        time.sleep(0.2)
    raise TimeoutError(f"no window named {name!r} on {display} after {timeout_s} s")


def press(display: str, window: str, key: str, times: int = 1, gap_s: float = 0.05) -> None:
    """Press and release ``key`` (an X keysym name such as ``Up`` or ``Return``) ``times`` times, as key
    auto-repeat does while a key is held."""
    for _ in range(times):
        subprocess.run(["xdotool", "key", "--window", window, key], env={**os.environ, "DISPLAY": display})
        time.sleep(gap_s)


class _ClientMessage(ctypes.Structure):
    _fields_ = [
        ("type", ctypes.c_int),
        ("serial", ctypes.c_ulong),
        ("send_event", ctypes.c_int),
        ("display", ctypes.c_void_p),
        ("window", ctypes.c_ulong),
        ("message_type", ctypes.c_ulong),
        ("format", ctypes.c_int),
        ("data", ctypes.c_long * 5),
    ]


class _Event(ctypes.Union):
    _fields_ = [("xclient", _ClientMessage), ("pad", ctypes.c_long * 24)]  # XEvent is 24 longs


def request_close(display: str, window: str) -> None:
    """Ask ``window`` to close as a window manager's close button does (``WM_DELETE_WINDOW``)."""
    x11 = ctypes.CDLL(ctypes.util.find_library("X11") or "libX11.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XInternAtom.restype = ctypes.c_ulong
    x11.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
    x11.XSendEvent.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_long, ctypes.c_void_p]
    x11.XFlush.argtypes = x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    dpy = x11.XOpenDisplay(display.encode())
    if not dpy:
        raise RuntimeError(f"cannot open X display {display}")
    try:
        event = _Event()
        msg = event.xclient
        msg.type = 33  # ClientMessage
        msg.window = int(window)
        msg.message_type = x11.XInternAtom(dpy, b"WM_PROTOCOLS", 0)
        msg.format = 32
        msg.data[0] = x11.XInternAtom(dpy, b"WM_DELETE_WINDOW", 0)
        msg.data[1] = 0  # CurrentTime
        x11.XSendEvent(dpy, int(window), 0, 0, ctypes.byref(event))
        x11.XFlush(dpy)
    finally:
        x11.XCloseDisplay(dpy)
