"""Switch MuJoCo's built-in stage timers off around the Playroom's physics steps.

MuJoCo times every stage of every ``mj_step`` (``mjData.timer``: step, forward, position, collision,
constraint, ...) through the global ``mjcb_time`` callback, and skips timing when that callback is NULL.
The ``mujoco`` Python bindings install a native callback at import (a steady clock; ``mujoco.get_mjcb_time()``
still reads ``None``, and ``mujoco.set_mjcb_time(None)`` installs that clock again), so every substep pays
for about 30 clock reads: in the Playroom (16 substeps per 30 Hz step) about 6 % of the physics time
(``benchmarks/physics_options.py``).

The timers feed only ``mjData.timer``, which nothing in lerobot-play reads, so with them off the
simulation is bit-for-bit the same (``tests/envs/test_engine_timers.py``). ``with engine_timers_off():``
clears the callback for the block and puts it back afterwards. It is process-wide (a global in
libmujoco): while a block runs, other MuJoCo work in the process (another thread's model, a viewer's
profiler) is not timed either. Blocks may nest and run in several threads; the last one out restores.
"""

from __future__ import annotations

import ctypes
import logging
import threading

from lerobot_play.envs.playroom.libmujoco import library

logger = logging.getLogger(__name__)


def _callback_slot() -> ctypes.c_void_p | None:
    """The ``mjcb_time`` global of the libmujoco that ``mujoco`` loaded, or None where it cannot be found."""
    lib = library()
    if lib is None:
        return None
    try:
        return ctypes.c_void_p.in_dll(lib, "mjcb_time")
    except ValueError as err:
        logger.debug("mjcb_time not reachable in %s: %s", lib, err)
        return None


class _TimersOff:
    """The context manager behind :func:`engine_timers_off` (one shared switch, reference-counted).

    Entered and left around every control step, so written for speed: :meth:`enter` and :meth:`exit` for
    callers that skip the ``with`` statement, bound lock methods, and the slot read and written as one
    machine word through a memoryview (half the cost of ctypes' ``.value``).
    """

    def __init__(self, slot: ctypes.c_void_p | None) -> None:
        self._slot = slot
        self._word = None if slot is None else memoryview(slot).cast("B").cast("P")  # the pointer; NULL = 0
        lock = threading.Lock()
        self._acquire, self._release = lock.acquire, lock.release
        self._depth = 0
        self._saved = 0

    def enter(self) -> None:
        """Clear the callback (the outermost block saves it)."""
        word = self._word
        if word is None:
            return
        self._acquire()
        if self._depth == 0:
            self._saved = word[0]
            word[0] = 0
        self._depth += 1
        self._release()

    def exit(self) -> None:
        """Leave a block; the last one out puts the saved callback back."""
        word = self._word
        if word is None:
            return
        self._acquire()
        self._depth -= 1
        if self._depth == 0:
            if word[0] == 0:  # a callback set inside the block (set_mjcb_time) stays
                word[0] = self._saved
            self._saved = 0
        self._release()

    def __enter__(self) -> None:
        self.enter()

    def __exit__(self, exc_type, exc, tb) -> None:
        self.exit()


_SWITCH = _TimersOff(_callback_slot())


def engine_timers_off() -> _TimersOff:
    """``with engine_timers_off():`` runs the block with MuJoCo's stage timers off (a no-op where the
    bindings' callback slot cannot be found: the block then runs with the timers on)."""
    return _SWITCH


def timers_enabled() -> bool:
    """Whether MuJoCo's stage timers run now (True where the callback slot cannot be reached)."""
    slot = _SWITCH._slot
    return slot is None or slot.value is not None
