"""Which floating-point kernels this process uses, and the "portable" set that makes play data CPU-independent.

A seed fixes every random draw of the play operator, the solvers and the random explorer, but not the last
bit of their arithmetic: numpy picks SIMD kernels for ``sin``/``cos``/``arctan2``/... at import time by the
CPU's features (AVX2 vs AVX-512), and its bundled OpenBLAS picks matrix kernels by CPU core type. Contact
physics amplifies a 1-ulp difference into a different recording within seconds, so the same
``lerobot-play record --seed=0`` gives other bytes on an AVX-512 Intel box than on an AVX2 AMD box (32 min,
seed 0: 57,613 vs 57,763 frames, 222 vs 238 task events). With :data:`PORTABLE_ENV` set before numpy is
imported, the AVX-512 box wrote exactly the AVX2 box's dataset (57,763 frames, 238 events, 2,362 cells).

``lerobot-play --numerics=portable <command> ...`` sets it by re-executing itself (:func:`reexec_argv`);
stock LeRobot commands take the same variables from the shell. Torch training is not covered: its kernels
(oneDNN, MKL) differ by CPU too, so trained policies, cloned play and success rates still vary by machine.
"""

from __future__ import annotations

import ctypes
import glob
import os
import platform
import re
from collections.abc import Mapping
from pathlib import Path

NUMERICS_FLAG = "--numerics"
NUMERICS_CHOICES = ("native", "portable")

_AVX512_TARGETS = "AVX512F AVX512CD AVX512_KNL AVX512_KNM AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL"
PORTABLE_ENV: dict[str, str] = {
    "OPENBLAS_CORETYPE": "Haswell",  # OpenBLAS's AVX2 kernels (what it picks on AVX2 Intel and AMD Zen)
    "NPY_DISABLE_CPU_FEATURES": _AVX512_TARGETS,  # numpy's AVX2 dispatch; names a CPU lacks are ignored
}
"""Environment for AVX2-level kernels on any x86-64 CPU with AVX2 (a no-op on an AVX2 machine)."""


def _normalized(key: str, value: str | None) -> object:
    if value is None:
        return None
    if key == "NPY_DISABLE_CPU_FEATURES":  # numpy takes comma-, tab- or space-separated names
        return frozenset(re.split(r"[,\s]+", value.strip().upper())) - {""}
    return value.strip().lower()


def portable_env_active(environ: Mapping[str, str] | None = None) -> bool:
    """True when every :data:`PORTABLE_ENV` variable has its portable value in ``environ`` (default: ours)."""
    env: Mapping[str, str] = os.environ if environ is None else environ
    return all(_normalized(k, env.get(k)) == _normalized(k, v) for k, v in PORTABLE_ENV.items())


def split_numerics_flag(argv: list[str]) -> tuple[str, list[str]]:
    """Remove ``--numerics=VALUE`` from ``argv`` (anywhere in it); return ``(VALUE or "native", the rest)``."""
    mode, rest = "native", []
    for arg in argv:
        if arg == NUMERICS_FLAG or arg.startswith(NUMERICS_FLAG + "="):
            _, _, mode = arg.partition("=")
            if mode not in NUMERICS_CHOICES:
                raise ValueError(f"{NUMERICS_FLAG}={mode!r}: expected one of {NUMERICS_CHOICES}")
        else:
            rest.append(arg)
    return mode, rest


def reexec_argv(mode: str, rest: list[str]) -> tuple[list[str], dict[str, str]] | None:
    """The ``(argv, env)`` to re-execute ``lerobot-play`` with for ``mode``, or None if this process will do.

    Portable numerics must be in the environment before numpy loads, and ``lerobot-play`` has imported
    numpy by the time it parses flags, so it starts itself again (``python -m lerobot_play.cli``).
    """
    if mode != "portable" or portable_env_active():
        return None
    import sys

    return [sys.executable, "-m", "lerobot_play.cli", *rest], {**os.environ, **PORTABLE_ENV}


def _openblas_core() -> str | None:
    import numpy as np

    libs = Path(np.__file__).parent.parent / "numpy.libs"
    for path in sorted(glob.glob(str(libs / "libscipy_openblas*"))):
        lib = ctypes.CDLL(path)
        for name in (
            "scipy_openblas_get_corename64_",
            "scipy_openblas_get_corename",
            "openblas_get_corename",
        ):
            if hasattr(lib, name):
                getter = getattr(lib, name)
                getter.restype = ctypes.c_char_p
                return getter().decode()
    return None


def fingerprint() -> dict:
    """What decides this process's floating-point results: CPU, numpy's SIMD kernels, OpenBLAS core, MuJoCo."""
    import mujoco
    import numpy as np
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    return {
        "machine": platform.machine(),
        "numpy": np.__version__,
        "numpy_simd": [name for name in __cpu_dispatch__ if __cpu_features__.get(name)],
        "openblas_core": _openblas_core(),
        "mujoco": mujoco.__version__,
        "portable": portable_env_active(),
    }


def describe(info: dict | None = None) -> str:
    """One line for logs and reports, e.g. ``x86_64, numpy 2.2.6 up to AVX2, OpenBLAS Haswell, ...``."""
    info = fingerprint() if info is None else info
    top = info["numpy_simd"][-1] if info["numpy_simd"] else "baseline"
    mode = "portable" if info["portable"] else "native"
    return (
        f"{info['machine']}, numpy {info['numpy']} SIMD up to {top}, OpenBLAS core {info['openblas_core']}, "
        f"mujoco {info['mujoco']} ({mode} numerics)"
    )
