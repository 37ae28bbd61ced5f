"""A continuous, symmetry-folded encoding of the Playroom's 19-D state, for the goal-conditioned policies.

The dataset keeps the paper's raw 19-D observation (robot 8 + environment 11, Euler angles and metres).
Learned from directly it is awkward: Euler angles wrap at +-pi, the block's three Euler angles name one
physical pose in eight ways (its cross-section is square and its ends alike: a flat block shows up in play
with roll 0, -pi/2 or +-pi), and the buttons, whose play std is 0.6 mm, land at ~15 sigma when pressed.
:func:`encode_state` maps a raw state (any leading shape, float) to :data:`ENCODED_DIM` features of order
one, with no dataset statistics:

====================  ====  ==================================================================================
part                  dims  encoding
====================  ====  ==================================================================================
end-effector position  3    ``(p - (0.40, 0.00, 0.10) m) / 0.10 m``: decimetres from a point above the desk
end-effector rotation  6    the first two columns of R_ee (``ee_euler_to_matrix``): continuous, no wrap
fingers                2    opening / 0.04 m (the joint's travel): 0 closed, 1 open
block position         3    as the end effector's
block long axis        6    ``u u^T`` (xx, yy, zz, xy, xz, yz) of the long axis u = R_block[:, 0]: the same
                            for u and -u (the block's two ends are alike)
block tilt             1    ``v_z^4 + w_z^4`` of the two short axes, minus its flat value's half: which face
                            is down, the same for the four 90-degree turns about the long axis
door, drawer           2    position / travel (0.28 m, 0.15 m)
buttons                3    displacement / travel (0.015 m): 0 up, ~0.6 pressed
====================  ====  ==================================================================================

Every feature is a smooth function of the physical pose, and two raw vectors that name the same pose (a
wrapped angle, a symmetric block orientation) encode identically (tested). State differences
(``state_delta_input``) are taken between encodings.
"""

from __future__ import annotations

import torch
from torch import Tensor

from lerobot_play.datasets.features import FULL_STATE_DIM

ENCODED_DIM = 26
"""Width of :func:`encode_state`'s output."""

ENV_FEATURES = slice(11, ENCODED_DIM)
"""The encoding's environment part (block position, long axis, tilt, fixtures): a goal in ``goal_space="env"``."""

STATE_ENCODINGS = ("raw", "continuous")
"""Policy field ``state_encoding``: the normalized raw 19-D state, or :func:`encode_state`'s features."""

POSITION_ORIGIN = (0.40, 0.0, 0.10)
"""Metres: the point positions are measured from (above the desk, in front of the arm)."""
POSITION_SCALE = 0.10
"""Metres per unit of an encoded position."""
FINGER_TRAVEL = 0.04
FIXTURE_TRAVEL = (0.28, 0.15, 0.015, 0.015, 0.015)
"""Metres: the travel of the door, the drawer and the three buttons."""


def _ee_rotation_columns(euler: Tensor) -> Tensor:
    """(..., 6) the first two columns of R = Rz(yaw) Rx(roll) Ry(pitch) (``state.ee_euler_to_matrix``)."""
    roll, pitch, yaw = euler.unbind(-1)
    cr, sr, cp, sp, cy, sy = roll.cos(), roll.sin(), pitch.cos(), pitch.sin(), yaw.cos(), yaw.sin()
    first = (cy * cp - sy * sr * sp, sy * cp + cy * sr * sp, -cr * sp)
    second = (-sy * cr, cy * cr, sr)
    return torch.stack([*first, *second], dim=-1)


def _block_axes(euler: Tensor) -> tuple[Tensor, Tensor, Tensor]:
    """The block's three body axes (..., 3) each, columns of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    roll, pitch, yaw = euler.unbind(-1)
    cr, sr, cp, sp, cy, sy = roll.cos(), roll.sin(), pitch.cos(), pitch.sin(), yaw.cos(), yaw.sin()
    u = torch.stack([cy * cp, sy * cp, -sp], dim=-1)
    v = torch.stack([cy * sp * sr - sy * cr, sy * sp * sr + cy * cr, cp * sr], dim=-1)
    w = torch.stack([cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr], dim=-1)
    return u, v, w


def encode_state(state: Tensor) -> Tensor:
    """The continuous encoding (..., :data:`ENCODED_DIM`) of raw 19-D states (..., 19).

    Raises:
        ValueError: when the last dim is not 19.
    """
    if state.shape[-1] != FULL_STATE_DIM:
        raise ValueError(
            f"encode_state: expected a raw {FULL_STATE_DIM}-D state in its last dim, got shape {tuple(state.shape)}"
        )
    origin = state.new_tensor(POSITION_ORIGIN)
    ee_pos = (state[..., 0:3] - origin) / POSITION_SCALE
    ee_rot = _ee_rotation_columns(state[..., 3:6])
    fingers = state[..., 6:8] / FINGER_TRAVEL
    block_pos = (state[..., 8:11] - origin) / POSITION_SCALE
    u, v, w = _block_axes(state[..., 11:14])
    ux, uy, uz = u.unbind(-1)
    long_axis = torch.stack([ux * ux, uy * uy, uz * uz, ux * uy, ux * uz, uy * uz], dim=-1)
    tilt = (v[..., 2] ** 4 + w[..., 2] ** 4 - 0.5).unsqueeze(-1)
    fixtures = state[..., 14:19] / state.new_tensor(FIXTURE_TRAVEL)
    return torch.cat([ee_pos, ee_rot, fingers, block_pos, long_axis, tilt, fixtures], dim=-1)
