"""The continuous state encoding: same physical pose -> same features, smooth, order-one scales."""

import math

import numpy as np
import pytest
import torch

from lerobot_play.envs.playroom.state import block_euler_to_matrix, ee_euler_to_matrix, matrix_to_block_euler
from lerobot_play.policies.common.state_encoding import ENCODED_DIM, ENV_FEATURES, encode_state


def _state(ee_euler=(0.0, 0.0, 0.0), block_euler=(0.0, 0.0, 0.0), fixtures=(0.0,) * 5) -> torch.Tensor:
    ee = [0.40, 0.0, 0.25, *ee_euler, 0.03, 0.03]
    env = [0.45, 0.1, 0.025, *block_euler, *fixtures]
    return torch.tensor(ee + env, dtype=torch.float64)


def _pose_matrix(rotation: np.ndarray) -> tuple[float, float, float]:
    return matrix_to_block_euler(rotation)


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_width_and_env_part():
    out = encode_state(_state())
    assert out.shape == (ENCODED_DIM,)
    assert out[ENV_FEATURES].shape == (ENCODED_DIM - 11,)


@pytest.mark.parametrize("quarter_turns", [1, 2, 3])
def test_block_turns_about_its_long_axis_encode_alike(quarter_turns):
    base = block_euler_to_matrix(np.array([0.3, -0.2, 0.7]))
    turned = base @ _rx(quarter_turns * math.pi / 2)
    a = encode_state(_state(block_euler=_pose_matrix(base)))
    b = encode_state(_state(block_euler=_pose_matrix(turned)))
    torch.testing.assert_close(a, b, atol=1e-9, rtol=0)


def test_block_end_for_end_flip_encodes_alike():
    base = block_euler_to_matrix(np.array([0.1, 0.4, -1.2]))
    flipped = base @ _rz(math.pi)  # the long axis reversed
    a = encode_state(_state(block_euler=_pose_matrix(base)))
    b = encode_state(_state(block_euler=_pose_matrix(flipped)))
    torch.testing.assert_close(a, b, atol=1e-9, rtol=0)


def test_flat_block_rolls_seen_in_play_are_one_pose():
    # A flat block shows roll 0, -pi/2 and +-pi in play: one physical pose.
    codes = [
        encode_state(_state(block_euler=(roll, 0.0, 0.5))) for roll in (0.0, -math.pi / 2, math.pi, -math.pi)
    ]
    for code in codes[1:]:
        torch.testing.assert_close(code, codes[0], atol=1e-9, rtol=0)


def test_block_yaw_and_upright_are_told_apart():
    flat = encode_state(_state(block_euler=(0.0, 0.0, 0.0)))
    turned = encode_state(_state(block_euler=(0.0, 0.0, math.pi / 2)))
    upright = encode_state(_state(block_euler=(0.0, math.pi / 2, 0.0)))
    edge = encode_state(_state(block_euler=(math.pi / 4, 0.0, 0.0)))
    for other in (turned, upright, edge):
        assert (flat - other).abs().max() > 0.4


def test_angle_wrap_is_continuous():
    a = encode_state(_state(ee_euler=(0.1, 0.2, math.pi - 1e-6), block_euler=(0.0, 0.0, math.pi - 1e-6)))
    b = encode_state(_state(ee_euler=(0.1, 0.2, -math.pi + 1e-6), block_euler=(0.0, 0.0, -math.pi + 1e-6)))
    torch.testing.assert_close(a, b, atol=1e-5, rtol=0)


def test_ee_rotation_matches_the_observation_convention():
    euler = np.array([0.3, -2.0, 1.1])
    rotation = ee_euler_to_matrix(euler)
    out = encode_state(_state(ee_euler=tuple(euler)))
    np.testing.assert_allclose(out[3:9].numpy(), np.concatenate([rotation[:, 0], rotation[:, 1]]), atol=1e-12)


def test_pressed_button_and_open_drawer_are_order_one():
    out = encode_state(_state(fixtures=(0.28, 0.15, 0.009, 0.0, 0.015)))
    np.testing.assert_allclose(out[-5:].numpy(), [1.0, 1.0, 0.6, 0.0, 1.0], atol=1e-12)


def test_rejects_other_widths():
    with pytest.raises(ValueError, match="19-D"):
        encode_state(torch.zeros(3, 18))
