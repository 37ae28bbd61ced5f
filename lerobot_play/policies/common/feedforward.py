"""``decoder_type="mlp"``: a feed-forward core with the recurrent core's interface, for the goal decoders.

LMP's and GCBC's decoder is an LSTM over ``[s_t, s_g, z]`` (LfP). With ``decoder_type="mlp"`` the same
decoder reads each step on its own through ``decoder_num_layers`` ReLU layers of ``decoder_hidden_size``
units: pi(a_t | s_t, s_g[, z], delta_t) with no memory of earlier steps. Everything else (windows, goals,
head, the plan for LMP) is unchanged, so the two decoders can be compared on equal terms; see
``docs/results/decoder_and_head.md`` for what that comparison showed.

The core is stateless but keeps :class:`~lerobot_play.policies.common.recurrent.RecurrentCore`'s calls: its
state is one (0, B, 0) tensor (no recurrent layers, B envs), so the policies' batch-size checks and
restarts work unchanged.
"""

from __future__ import annotations

import torch
from torch import Tensor, nn

from lerobot_play.policies.common.recurrent import RecurrentCore, RecurrentState

DECODER_TYPES = ("rnn", "mlp")
"""Goal-decoder cores: the recurrent core of the paper, or a per-step MLP."""


class FeedForwardCore(nn.Module):
    """``num_layers`` ReLU layers of ``hidden_size`` units, applied to every step independently.

    Args:
        input_size: features per step.
        hidden_size: units per layer (the width of its output).
        num_layers: stacked layers (>= 1).
    """

    def __init__(self, input_size: int, hidden_size: int, num_layers: int) -> None:
        super().__init__()
        if num_layers < 1:
            raise ValueError(f"num_layers must be >= 1, got {num_layers}")
        self.hidden_size = hidden_size
        layers: list[nn.Module] = []
        for i in range(num_layers):
            layers += [nn.Linear(input_size if i == 0 else hidden_size, hidden_size), nn.ReLU()]
        self.mlp = nn.Sequential(*layers)

    def forward(self, x: Tensor, state: RecurrentState | None = None) -> tuple[Tensor, RecurrentState]:
        """(B, T, input_size) -> (B, T, hidden_size) and the (unchanged, empty) state."""
        empty = self.initial_state(x.shape[0], x.device, x.dtype) if state is None else state
        return self.mlp(x), empty

    def initial_state(self, batch_size: int, device: torch.device, dtype: torch.dtype) -> RecurrentState:
        """The empty state of ``batch_size`` envs: one (0, B, 0) tensor."""
        return (torch.zeros(0, batch_size, 0, device=device, dtype=dtype),)

    def step(self, x: Tensor, state: RecurrentState) -> tuple[Tensor, RecurrentState]:
        """(B, input_size) -> (B, hidden_size); the state passes through."""
        return self.mlp(x), state


def make_decoder_core(
    decoder_type: str, input_size: int, hidden_size: int, num_layers: int, rnn_type: str
) -> RecurrentCore | FeedForwardCore:
    """The goal decoder's core: ``"rnn"`` (a :class:`RecurrentCore` of ``rnn_type``) or ``"mlp"``."""
    if decoder_type == "rnn":
        return RecurrentCore(input_size, hidden_size, num_layers, rnn_type)
    if decoder_type == "mlp":
        return FeedForwardCore(input_size, hidden_size, num_layers)
    raise ValueError(f"decoder_type must be one of {DECODER_TYPES}, got {decoder_type!r}")
