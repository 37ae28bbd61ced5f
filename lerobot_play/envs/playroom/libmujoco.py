"""The libmujoco that the ``mujoco`` bindings loaded, reached through ctypes.

Two uses: its globals (the ``mjcb_time`` slot of :mod:`.engine_timers`), and calls of small C routines
with their arguments fixed once (:func:`bind`), for the controller's per-step quaternion, Jacobian and
Cholesky routines. The bindings' wrappers convert and check every array argument on every call (0.6-0.9 us
a call for the quaternion routines on a Zen 3 core, hot); a ctypes call with prepared pointers costs
0.3-0.5 us and runs the same C function on the same memory, so it gives the same bits. Where the library
cannot be found, :func:`bind` returns the bindings' function with the same arguments instead.
"""

from __future__ import annotations

import ctypes
import functools
import glob
import logging
import os
from collections.abc import Callable

import mujoco
import numpy as np

logger = logging.getLogger(__name__)

_LIBRARY_PATTERNS = ("libmujoco.so*", "libmujoco*.dylib", "mujoco.dll")


@functools.cache
def library() -> ctypes.PyDLL | None:
    """The libmujoco in the ``mujoco`` package (loading it again returns the bindings' copy), or None where
    it cannot be found. A ``PyDLL``: its calls keep the GIL, which suits routines of a microsecond."""
    for pattern in _LIBRARY_PATTERNS:
        for path in sorted(glob.glob(os.path.join(mujoco.__path__[0], pattern))):
            try:
                return ctypes.PyDLL(path)
            except OSError as err:
                logger.debug("libmujoco not loadable from %s: %s", path, err)
    return None


def bind(name: str, *args: object, c_args: tuple[object, ...] | None = None) -> Callable[[], object]:
    """The call ``mujoco.<name>(*args)`` as a function of no arguments, through ctypes where it can be.

    Args:
        name: a MuJoCo C function (``mju_mulQuat``, ``mj_jacSite``, ...).
        args: the bindings' arguments: float64 C-contiguous arrays, ``MjModel``/``MjData``, ints, floats,
            and ``ctypes.c_double`` holders for a scalar that changes from call to call (its ``value`` at
            the time of the call is passed).
        c_args: the C function's arguments where they differ from the bindings' (a length ``n`` the bindings
            infer from an array); the same kinds of values.

    The arrays and MuJoCo objects must keep their memory for as long as the call is used (the returned call
    holds references to them, so they stay alive; buffers of ``mjData`` never move).

    Raises:
        ValueError: if an array argument is not float64 and C-contiguous (ctypes would read it wrongly).
    """
    fallback = _bindings_call(getattr(mujoco, name), args)
    lib = library()
    if lib is None:
        return fallback
    try:
        func = lib[name]  # a new function object: its restype is ours alone
    except AttributeError:
        return fallback
    func.restype = None  # every routine bound here returns void or an int nobody reads
    values = args if c_args is None else c_args
    return functools.partial(func, *(_c_value(v) for v in values))


def _bindings_call(func: Callable[..., object], args: tuple[object, ...]) -> Callable[[], object]:
    if not any(isinstance(v, ctypes.c_double) for v in args):
        return functools.partial(func, *args)

    def call() -> object:
        return func(*[v.value if isinstance(v, ctypes.c_double) else v for v in args])

    return call


def _c_value(value: object) -> object:
    if isinstance(value, ctypes.c_double):
        return value  # ctypes reads its value at each call
    if isinstance(value, np.ndarray):
        if value.dtype != np.float64 or not value.flags.c_contiguous:
            raise ValueError(f"bind: expected a float64 C-contiguous array, got {value.dtype} {value.flags}")
        return value.ctypes.data_as(ctypes.c_void_p)  # holds a reference to the array
    if isinstance(value, mujoco.MjModel | mujoco.MjData):
        return _Address(value)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(
            f"bind: expected an array, MjModel, MjData, int or float, got {type(value).__name__}"
        )
    return ctypes.c_int(value) if isinstance(value, int) else ctypes.c_double(value)


class _Address(ctypes.c_void_p):
    """The address of an ``mjModel``/``mjData``, holding a reference to its Python object."""

    def __init__(self, owner: mujoco.MjModel | mujoco.MjData) -> None:
        super().__init__(owner._address)
        self.owner = owner
