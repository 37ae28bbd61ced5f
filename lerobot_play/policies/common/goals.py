"""Goals for the goal-conditioned play policies (LMP, GCBC): hindsight relabelling and eval-time goals.

Hindsight relabelling (LfP): any window of play is a demonstration of how to reach the state at its
end, so the goal of a training window is the state at the window's **last real step**. Windows from
:meth:`~lerobot_play.policies.common.windows.FrameTable.windows` are cut short where an episode ends and
padded to the batch's longest window (padded slots repeat the last real frame); the goal is therefore
read from ``WindowBatch.goal``, which is the gatherer's last-real-step value (``WindowBatch.last``), never
slot ``T - 1``, unless ``goal_relabelling`` (:mod:`.relabelling`) gave the window's first frame another goal.

Goal spaces (config field ``goal_space``):

- ``"full"``: the whole 19-D state, robot 8 + environment 11 (LfP, state observations).
- ``"env"``: only the 11 environment dims (the scene the task must produce; the arm pose is free).

At evaluation the env provides the goal of the current task instance as ``observation.goal`` (19-D, in
the order of :data:`~lerobot_play.datasets.features.FULL_STATE_NAMES`). The preprocessor normalizes it
with the stats of the state it mirrors (see :mod:`.goal_processor`); :func:`select_goal_dims` then keeps
the dims of the configured goal space.
"""

from __future__ import annotations

from collections.abc import Mapping

import torch
from torch import Tensor

from lerobot_play.datasets.features import ENV_DIM, FULL_STATE_DIM, OBS_ENV_STATE, OBS_STATE, STATE_DIM
from lerobot_play.policies.common.state_encoding import ENCODED_DIM, ENV_FEATURES, encode_state

GOAL_SPACES = ("full", "env")
"""Which dims of the 19-D state a goal holds: all of them, or the 11 environment dims."""

STATE_KEYS = (OBS_STATE, OBS_ENV_STATE)
"""The two state inputs, concatenated in this order into the 19-D state (robot 8, environment 11)."""


def goal_dim(goal_space: str) -> int:
    """Width of a goal in ``goal_space``."""
    check_goal_space(goal_space)
    return FULL_STATE_DIM if goal_space == "full" else ENV_DIM


def check_goal_space(goal_space: str) -> None:
    """Raise ValueError naming the field when ``goal_space`` is not one of :data:`GOAL_SPACES`."""
    if goal_space not in GOAL_SPACES:
        raise ValueError(f"goal_space must be one of {GOAL_SPACES}, got {goal_space!r}")


def select_goal_dims(full_state: Tensor, goal_space: str) -> Tensor:
    """The goal-space dims of a (..., 19) state: (..., 19) for ``"full"``, (..., 11) for ``"env"``."""
    check_goal_space(goal_space)
    if full_state.shape[-1] != FULL_STATE_DIM:
        raise ValueError(
            f"a goal is taken from a {FULL_STATE_DIM}-D state (robot {STATE_DIM} + environment {ENV_DIM}), "
            f"got last dim {full_state.shape[-1]} (shape {tuple(full_state.shape)})"
        )
    return full_state if goal_space == "full" else full_state[..., STATE_DIM:]


def full_state(values: Mapping[str, Tensor]) -> Tensor:
    """Concatenate ``observation.state`` and ``observation.environment_state``: (..., 8 + 11)."""
    for key in STATE_KEYS:
        if key not in values:
            raise KeyError(f"a goal-conditioned policy needs {key!r}; got keys {sorted(values)}")
    return torch.cat([values[OBS_STATE], values[OBS_ENV_STATE]], dim=-1)


def last_real_step(window: Tensor, is_pad: Tensor) -> Tensor:
    """Value at each window's last real (non-padded) step.

    Args:
        window: (B, T, D) window values.
        is_pad: (B, T) bool, True on padded slots; real steps must come first.

    Returns:
        (B, D) the values at index ``(number of real steps) - 1`` of each window.

    Raises:
        ValueError: when a window has no real step or its padding is not a suffix.
    """
    if is_pad.shape != window.shape[:2]:
        raise ValueError(f"is_pad has shape {tuple(is_pad.shape)}; expected {tuple(window.shape[:2])}")
    lengths = (~is_pad).sum(dim=1)  # (B,)
    if int(lengths.min()) < 1:
        raise ValueError("every window needs at least one real (non-padded) step; got an all-padding window")
    steps = torch.arange(window.shape[1], device=is_pad.device)  # (T,)
    if not torch.equal(is_pad, steps.unsqueeze(0) >= lengths.unsqueeze(1)):
        raise ValueError("is_pad must mark a suffix of each window (real steps first, then padding)")
    index = (lengths - 1).view(-1, 1, 1).expand(-1, 1, window.shape[2])  # (B, 1, D)
    return window.gather(1, index).squeeze(1)  # (B, D)


def encode_input(state: Tensor, encoding: str, clip: float) -> Tensor:
    """The network input (..., S) of (..., 19) states as the preprocessor left them: the continuous
    encoding of raw states (``"continuous"``, :mod:`.state_encoding`) or the normalized states clipped to
    ``[-clip, clip]`` (``"raw"``)."""
    if encoding == "continuous":
        return encode_state(state)
    return state.clamp(-clip, clip)


def input_state_dim(encoding: str) -> int:
    """Width of :func:`encode_input`'s output: 26 (continuous) or 19 (raw)."""
    return ENCODED_DIM if encoding == "continuous" else FULL_STATE_DIM


def input_goal_dim(goal_space: str, encoding: str) -> int:
    """Width of a goal input in ``goal_space`` under ``encoding``: 26 / 15 (continuous), 19 / 11 (raw)."""
    check_goal_space(goal_space)
    if encoding == "continuous":
        return ENCODED_DIM if goal_space == "full" else ENCODED_DIM - ENV_FEATURES.start
    return goal_dim(goal_space)


def goal_from_input(x: Tensor, goal_space: str, encoding: str) -> Tensor:
    """The goal-space part (..., G) of a network-input state ``x`` (:func:`encode_input`'s output)."""
    check_goal_space(goal_space)
    if encoding != "continuous":
        return select_goal_dims(x, goal_space)
    if x.shape[-1] != ENCODED_DIM:
        raise ValueError(f"an encoded goal is taken from a {ENCODED_DIM}-D input, got shape {tuple(x.shape)}")
    return x if goal_space == "full" else x[..., ENV_FEATURES]


def hindsight_goal(last_values: Mapping[str, Tensor], goal_space: str, encoding: str, clip: float) -> Tensor:
    """Hindsight goal (B, G) from the values ``{key: (B, D)}`` at each window's goal frame."""
    return goal_from_input(encode_input(full_state(last_values), encoding, clip), goal_space, encoding)
