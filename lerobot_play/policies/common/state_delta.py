"""The state change s_t - s_{t-1} as an extra policy input (``state_delta_input``).

Play actions are changes of the end-effector *target*: what the operator does next is mostly what it was
doing a moment ago. A recurrent network can in principle read the arm's motion from two consecutive
states, but in normalized units one step moves the arm by about 1 % of a state's spread, and on the CPU
budgets of this project the LSTM decoders never learnt to use it (teacher-forced correlation of the
predicted mean with the recorded position actions about 0 after 500 steps, while a linear fit on
``(s_t, s_t - s_{t-1})`` explains 64-86 % of their variance; ``docs/results/state_delta_input.md``).

With ``state_delta_input`` on, the policy feeds ``delta_t = (s_t - s_{t-1}) * scale`` (normalized states;
``scale`` = 1 / the spread of the within-episode differences of the training set, so each dimension has
unit spread) to the recurrent core next to ``s_t``, and straight to the action head next to the core's
features (a skip connection: the head can map the current motion onto the next action linearly from the
first step of training). ``delta`` is zero at an episode's first frame. ``scale`` is a buffer: it is fitted
once from the training table and saved with the weights.

Training and acting see the same quantity: a training window starting at frame ``i`` uses frame ``i - 1``
of the same episode as its previous state (the window's first delta is zero only at an episode start), and
an acting policy keeps the previous observed state of every env across its own re-planning restarts, and
forgets it on ``reset()`` (new episodes).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import torch
from torch import Tensor, nn

if TYPE_CHECKING:
    from lerobot_play.policies.common.windows import FrameTable

_MIN_SPREAD = 1e-6
"""Differences of a dimension that never changed in the data (spread ~ 0) are scaled by 1 / this floor."""


class StateDelta(nn.Module):
    """Scaled state differences of (normalized) states.

    Args:
        state_dim: width of the state the differences are taken of.
        clip: scaled differences are clipped to ``[-clip, clip]`` (a reset or a teleport is one huge step).
    """

    scale: Tensor

    def __init__(self, state_dim: int, clip: float) -> None:
        super().__init__()
        self.clip = clip
        self.register_buffer("scale", torch.ones(state_dim))  # saved with the weights

    @property
    def state_dim(self) -> int:
        return int(self.scale.shape[0])

    @torch.no_grad()
    def fit(self, differences: Tensor) -> None:
        """Set ``scale`` to 1 / the standard deviation of ``differences`` (N, D), per dimension."""
        if differences.dim() != 2 or differences.shape[1] != self.state_dim:
            raise ValueError(
                f"state differences have shape {tuple(differences.shape)}; expected (N, {self.state_dim})"
            )
        if differences.shape[0] < 2:
            raise ValueError(
                f"need at least 2 state differences to fit their spread, got {differences.shape[0]}"
            )
        spread = differences.double().std(dim=0).clamp_min(_MIN_SPREAD)
        self.scale.copy_((1.0 / spread).to(self.scale.dtype))

    def _scaled(self, difference: Tensor) -> Tensor:
        return (difference * self.scale).clamp(-self.clip, self.clip)

    def window(self, states: Tensor, previous: Tensor) -> Tensor:
        """Scaled differences (B, T, D) of a window ``states`` (B, T, D) whose step 0 follows ``previous`` (B, D)."""
        before = torch.cat([previous.unsqueeze(1), states[:, :-1]], dim=1)  # (B, T, D)
        return self._scaled(states - before)

    def step(self, state: Tensor, previous: Tensor | None) -> Tensor:
        """Scaled difference (B, D) of one step; zero when there is no ``previous`` state (episode start)."""
        if previous is None:
            return torch.zeros_like(state)
        if previous.shape != state.shape:
            raise ValueError(
                f"previous state has shape {tuple(previous.shape)} but the state has {tuple(state.shape)}: the "
                "number of envs changed without a reset()"
            )
        return self._scaled(state - previous)


def fit_state_delta(
    delta: StateDelta | None,
    table: FrameTable,
    keys: Sequence[str],
    transform: Callable[[Tensor], Tensor] | None = None,
) -> None:
    """Fit ``delta``'s scale to the within-episode differences of the training table's ``keys`` (no-op if None),
    taken of ``transform`` of the concatenated columns (the policy's state encoding) when given."""
    if delta is not None:
        delta.fit(table.within_episode_differences(keys, transform))


class PreviousState:
    """The previous observed (normalized) state of every env, for acting with ``state_delta_input``."""

    def __init__(self) -> None:
        self.value: Tensor | None = None
        self.fresh: Tensor | None = None  # (B,) bool: envs whose next delta is an episode start

    def reset(self) -> None:
        """Forget every env's previous state (new episodes)."""
        self.value, self.fresh = None, None

    def reset_envs(self, done: Tensor) -> None:
        """Forget the previous state of the envs where ``done`` (B,) is True (their delta restarts at 0)."""
        if self.value is None:
            return
        done = done.to(self.value.device, torch.bool)
        self.fresh = done if self.fresh is None else self.fresh | done

    def delta(self, delta: StateDelta | None, state: Tensor) -> Tensor | None:
        """The scaled difference (B, D) of ``state`` from the previous one, then remember ``state``.

        None (and nothing remembered) for a policy built without ``state_delta_input`` (``delta`` None).
        """
        if delta is None:
            return None
        out = delta.step(state, self.value)
        if self.fresh is not None:
            out = torch.where(self.fresh.unsqueeze(-1), torch.zeros_like(out), out)
        self.value, self.fresh = state, None
        return out
