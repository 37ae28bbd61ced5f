"""ctypes calls of libmujoco's routines (``libmujoco.bind``) give the bindings' bits, and the controller steps
the same trajectory through them as through the bindings' fallback."""

from __future__ import annotations

import ctypes

import mujoco
import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom import libmujoco
from lerobot_play.envs.playroom.env import PlayroomEnv

SAMPLES = 2000


def _unit(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.standard_normal(n)
    return v / np.linalg.norm(v)


def test_the_library_is_the_bindings_own():
    lib = libmujoco.library()
    if lib is None:
        pytest.skip("libmujoco not found next to the bindings: bind() falls back to them")
    version = lib["mj_versionString"]
    version.restype = ctypes.c_char_p
    assert version().decode() == mujoco.mj_versionString()


def test_bound_routines_give_the_bindings_bits():
    rng = np.random.default_rng(0)
    qa, qb, v3, m9, angle = np.zeros(4), np.zeros(4), np.zeros(3), np.zeros(9), ctypes.c_double()
    out4, out3 = np.zeros(4), np.zeros(3)
    a6, lam, y, rhs = np.zeros((6, 6)), np.zeros((6, 6)), np.zeros(6), np.zeros(6)
    a_flat, lam_flat = a6.reshape(36), lam.reshape(36)
    cases = [  # (bound call, the bindings' call, output)
        (libmujoco.bind("mju_mulQuat", out4, qa, qb), lambda: mujoco.mju_mulQuat(out4, qa, qb), out4),
        (libmujoco.bind("mju_subQuat", out3, qa, qb), lambda: mujoco.mju_subQuat(out3, qa, qb), out3),
        (libmujoco.bind("mju_rotVecQuat", out3, v3, qa), lambda: mujoco.mju_rotVecQuat(out3, v3, qa), out3),
        (libmujoco.bind("mju_mat2Quat", out4, m9), lambda: mujoco.mju_mat2Quat(out4, m9), out4),
        (
            libmujoco.bind("mju_axisAngle2Quat", out4, v3, angle),
            lambda: mujoco.mju_axisAngle2Quat(out4, v3, angle.value),
            out4,
        ),
    ]
    for _ in range(SAMPLES):
        qa[:], qb[:], v3[:] = _unit(rng, 4), _unit(rng, 4), rng.standard_normal(3)
        mujoco.mju_quat2Mat(m9, _unit(rng, 4))
        angle.value = float(rng.uniform(-np.pi, np.pi))
        for bound, reference, out in cases:
            bound()
            got = out.tobytes()
            reference()
            assert got == out.tobytes()
    # the element-wise routines against numpy's subtract and add, and the Cholesky pair against the bindings
    sub = libmujoco.bind("mju_sub", y, rhs, y, c_args=(y, rhs, y, 6))
    add = libmujoco.bind("mju_addTo", a_flat, lam_flat, c_args=(a_flat, lam_flat, 36))
    factor = libmujoco.bind("mju_cholFactor", a6, 0.0, c_args=(a6, 6, 0.0))
    solve = libmujoco.bind("mju_cholSolve", y, a6, rhs, c_args=(y, a6, rhs, 6))
    for _ in range(SAMPLES):
        rhs[:], y[:] = rng.standard_normal(6) * 10.0 ** rng.integers(-8, 8), rng.standard_normal(6)
        expected = np.subtract(rhs, y)
        sub()
        assert y.tobytes() == expected.tobytes()
        j = rng.standard_normal((6, 7))
        a6[:], lam[:] = j @ j.T, 0.0025 * np.eye(6)
        expected = a6 + lam
        add()
        assert a6.tobytes() == expected.tobytes()
        reference = a6.copy()
        mujoco.mju_cholFactor(reference, 0.0)
        factor()
        assert a6.tobytes() == reference.tobytes()
        y_ref = np.zeros(6)
        mujoco.mju_cholSolve(y_ref, reference, rhs)
        solve()
        assert y.tobytes() == y_ref.tobytes()


def test_bind_refuses_arrays_ctypes_would_misread():
    with pytest.raises(ValueError, match="float64 C-contiguous"):
        libmujoco.bind("mju_mulQuat", np.zeros(8)[::2], np.zeros(4), np.zeros(4))
    with pytest.raises(ValueError, match="float64 C-contiguous"):
        libmujoco.bind("mju_mulQuat", np.zeros(4, np.float32), np.zeros(4), np.zeros(4))


def _trace(env: PlayroomEnv, actions: np.ndarray) -> bytes:
    resolve, resolves = env.controller._resolve_at_limits, []

    def counted(*args):
        resolves.append(1)
        return resolve(*args)

    env.controller._resolve_at_limits = counted
    obs, _ = env.reset(seed=5)
    chunks = [obs[F.ENV_KEY_STATE].tobytes()]
    d = env.physics.data
    for a in actions:
        obs, *_ = env.step(a)
        chunks += [obs[F.ENV_KEY_STATE].tobytes(), obs[F.ENV_KEY_ENV_STATE].tobytes(), d.ctrl.tobytes()]
    assert len(resolves) > 10  # the joint-limit re-solve ran
    return b"".join(chunks)


def test_the_controller_steps_the_same_through_the_bindings(monkeypatch):
    """Random actions, then a push to the stops (the joint-limit re-solve), with and without ctypes."""
    lo, hi = F.ACTION_LOW, F.ACTION_HIGH
    rng = np.random.default_rng(1)
    push = np.tile(hi, (120, 1))
    push[:, 6:] = lo[6:]
    actions = np.concatenate(
        [rng.uniform(lo, hi, size=(120, 8)), push, 3 * rng.uniform(lo, hi, size=(60, 8))]
    )
    fast_env = PlayroomEnv(max_episode_steps=1000)
    if libmujoco.library() is not None:
        assert fast_env.controller._c_mul_quat.func is not mujoco.mju_mulQuat  # through ctypes
    fast = _trace(fast_env, actions)
    monkeypatch.setattr(libmujoco, "library", lambda: None)
    slow_env = PlayroomEnv(max_episode_steps=1000)
    assert slow_env.controller._c_mul_quat.func is mujoco.mju_mulQuat  # the bindings
    assert _trace(slow_env, actions) == fast
