"""How a recurrent decoder's parts are joined: the core, the optional state change and input skip, the head.

Play-BC's network and the goal-conditioned decoder (LMP, GCBC) build the same parts and call
:func:`decode_window` (training, a whole window) and :func:`decode_step` (acting, one step), so both
policies and both passes wire them identically:

- core input: ``[inputs, delta_t]`` (``delta_t`` only with ``state_delta_input``,
  :mod:`~lerobot_play.policies.common.state_delta`);
- head input: ``[h_t, delta_t, skip(core input)]`` (each part only where it exists; the skip with
  ``input_skip_size``, :mod:`~lerobot_play.policies.common.input_skip`), of width :func:`head_input_size`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch
from torch import Tensor

if TYPE_CHECKING:
    from lerobot_play.policies.common.discretized_logistic import (
        DiscretizedLogisticHead,
        DiscretizedLogisticMixture,
    )
    from lerobot_play.policies.common.feedforward import FeedForwardCore
    from lerobot_play.policies.common.gaussian_head import FixedScaleGaussian, GaussianHead
    from lerobot_play.policies.common.input_skip import InputSkip
    from lerobot_play.policies.common.recurrent import RecurrentCore, RecurrentState
    from lerobot_play.policies.common.state_delta import StateDelta


def head_input_size(hidden_size: int, delta: StateDelta | None, skip: InputSkip | None) -> int:
    """Width of the head's input that :func:`decode_window` / :func:`decode_step` build from these parts."""
    return (
        hidden_size + (delta.state_dim if delta is not None else 0) + (skip.size if skip is not None else 0)
    )


def decode_window(
    core: RecurrentCore | FeedForwardCore,
    head: DiscretizedLogisticHead | GaussianHead,
    delta: StateDelta | None,
    inputs: Tensor,
    states: Tensor,
    previous: Tensor | None,
    skip: InputSkip | None = None,
) -> DiscretizedLogisticMixture | FixedScaleGaussian:
    """Teacher-forced pass over a window: ``inputs`` (B, T, F) into the core, its features into the head.

    With ``delta``, the scaled changes of ``states`` (B, T, S) after ``previous`` (B, S; None: zero change at
    t = 0) are appended to the core's inputs and to the head's features. With ``skip``
    (:mod:`~lerobot_play.policies.common.input_skip`), the head also reads ``skip`` of the core's inputs.
    """
    change = None
    if delta is not None:
        change = delta.window(states, states[:, 0] if previous is None else previous)  # (B, T, S)
        inputs = torch.cat([inputs, change], dim=-1)
    features, _ = core(inputs)  # (B, T, H)
    return head(_head_features(features, change, skip, inputs))


def decode_step(
    core: RecurrentCore | FeedForwardCore,
    head: DiscretizedLogisticHead | GaussianHead,
    delta: StateDelta | None,
    inputs: Tensor,
    change: Tensor | None,
    rnn_state: RecurrentState,
    skip: InputSkip | None = None,
) -> tuple[DiscretizedLogisticMixture | FixedScaleGaussian, RecurrentState]:
    """One acting step of :func:`decode_window`: ``inputs`` (B, F), the state ``change`` (B, S) or None."""
    if (change is None) != (delta is None):
        raise ValueError(
            f"built with state_delta_input={delta is not None} but given "
            f"{'no' if change is None else 'a'} state change"
        )
    if change is not None:
        inputs = torch.cat([inputs, change], dim=-1)
    features, rnn_state = core.step(inputs, rnn_state)  # (B, H)
    return head(_head_features(features, change, skip, inputs)), rnn_state


def _head_features(features: Tensor, change: Tensor | None, skip: InputSkip | None, inputs: Tensor) -> Tensor:
    """``[h, change, skip(inputs)]`` (the parts that exist), the head's input."""
    parts = [features]
    if change is not None:
        parts.append(change)
    if skip is not None:
        parts.append(skip(inputs))
    return parts[0] if len(parts) == 1 else torch.cat(parts, dim=-1)
