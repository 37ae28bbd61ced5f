"""SceneState <-> 19-D vector, and the Euler conversions it relies on."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom.state import SceneState, euler_xyz_to_matrix, matrix_to_euler_xyz


def test_round_trip_through_the_19_vector():
    rng = np.random.default_rng(0)
    v = rng.uniform(F.STATE_LOW.tolist() + F.ENV_LOW.tolist(), F.STATE_HIGH.tolist() + F.ENV_HIGH.tolist())
    s = SceneState.from_vector(v)
    np.testing.assert_array_equal(s.to_vector(), v)
    assert s.door == v[F.FULL_STATE_NAMES.index("door")]
    assert s.drawer == v[F.FULL_STATE_NAMES.index("drawer")]
    np.testing.assert_array_equal(s.buttons, v[-3:])
    np.testing.assert_array_equal(s.block_pos, v[8:11])
    obs = SceneState.from_observation(v[:8].astype(np.float32), v[8:].astype(np.float32))
    np.testing.assert_allclose(obs.to_vector(), v, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize(
    "bad",
    [np.zeros(18), np.zeros((19, 1)), np.full(19, np.nan), np.r_[np.zeros(18), np.inf]],
    ids=["short", "2d", "nan", "inf"],
)
def test_bad_vectors_are_rejected_with_the_field_name(bad):
    with pytest.raises(ValueError, match="vector"):
        SceneState.from_vector(bad)


def test_euler_round_trip_including_gimbal_lock():
    rng = np.random.default_rng(1)
    angles = [tuple(rng.uniform(-math.pi, math.pi, 3) * (1, 0.5, 1)) for _ in range(50)]
    angles += [(0.0, math.pi / 2, 0.7), (0.0, -math.pi / 2, -2.0), (0.3, math.pi / 2, 0.0)]
    for euler in angles:
        r = euler_xyz_to_matrix(euler)
        back = euler_xyz_to_matrix(matrix_to_euler_xyz(r))
        np.testing.assert_allclose(back, r, atol=1e-9)


def test_block_axis_helpers():
    flat = SceneState.from_vector(np.r_[np.zeros(8), 0.4, 0.0, 0.025, 0.0, 0.0, math.pi / 2, np.zeros(5)])
    upright = SceneState.from_vector(np.r_[np.zeros(8), 0.4, 0.0, 0.05, 0.0, -math.pi / 2, 0.0, np.zeros(5)])
    assert flat.block_long_axis_up() == pytest.approx(0.0, abs=1e-9)
    assert upright.block_long_axis_up() == pytest.approx(1.0)
    np.testing.assert_allclose(flat.block_yaw_axis(), [0.0, 1.0], atol=1e-9)
    assert upright.block_yaw_axis() == (0.0, 0.0)


def test_the_envs_fast_snapshot_has_the_fields_of_the_dataclass_one():
    """``_of_views`` (the env's per-step path, no dataclass ``__init__``) builds the same snapshot as the
    constructor: the same fields, values and types, still frozen."""
    v = np.random.default_rng(0).standard_normal(F.FULL_STATE_DIM)
    views = SceneState._vector_views(v)
    fast = SceneState._of_views(views, float(v[14]), float(v[15]), lights=(True, False, True))
    slow = SceneState(*views[:5], float(v[14]), float(v[15]), views[5], lights=(True, False, True))
    assert repr(fast) == repr(slow)
    assert vars(fast).keys() == vars(slow).keys()
    for name, value in vars(slow).items():
        assert type(getattr(fast, name)) is type(value)
    np.testing.assert_array_equal(fast.to_vector(), v)
    with pytest.raises(AttributeError):
        fast.door = 0.0
