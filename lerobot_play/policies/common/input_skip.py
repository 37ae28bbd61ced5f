"""``input_skip_size``: a feed-forward path from the decoder's step input straight to the mixture head.

The recurrent decoders read ``[s_t, s_g, z]`` (Play-BC: ``s_t``) through a stacked LSTM only. At CPU
budgets (a 2 x 128 decoder, thousands of steps) the LSTM never learns even the plain function of its
current input that the actions follow: on scripted-solver demonstrations, where a two-layer MLP of
``(s_t, s_g)`` predicts the position actions with held-out correlation 0.81-0.96 within 4,000 steps, the
same data through the LSTM reaches 0.09-0.37 in 1,500 steps (``docs/results/decoder_input_skip.md``). With ``input_skip_size = H``
the head reads ``[h_t, MLP(x_t)]``, where ``x_t`` is the core's input of the step (including the state
change with ``state_delta_input``) and the MLP has two ReLU layers of ``H`` units: the decoder is then at
least a feed-forward policy, with the recurrent features on top. Off (0) in the paper's configs.
"""

from __future__ import annotations

from torch import Tensor, nn


class InputSkip(nn.Module):
    """Two ReLU layers of ``size`` units over the decoder's step input (any leading batch/time axes)."""

    def __init__(self, in_features: int, size: int) -> None:
        super().__init__()
        self.size = size
        self.mlp = nn.Sequential(nn.Linear(in_features, size), nn.ReLU(), nn.Linear(size, size), nn.ReLU())

    def forward(self, x: Tensor) -> Tensor:
        return self.mlp(x)


def make_input_skip(in_features: int, size: int) -> InputSkip | None:
    """The skip path of a decoder whose core reads ``in_features`` per step, or None when ``size`` is 0."""
    return InputSkip(in_features, size) if size else None
