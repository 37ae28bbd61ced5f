"""A stacked LSTM/GRU with two entry points over one set of weights.

Training runs the fused multi-layer ``nn.LSTM`` / ``nn.GRU`` over whole (B, T, D) windows (cuDNN on GPU,
oneDNN on CPU, bf16 under autocast). Acting runs one step at a time through ``torch.lstm_cell`` /
``torch.gru_cell`` on the *same* parameters: a one-step call of ``nn.LSTM`` is 2-10x slower than the cell
kernels (perf-notes), which matters when unrolling a policy in many envs for hours of cloned play.
"""

from __future__ import annotations

import torch
from torch import Tensor, nn

RNN_TYPES = ("lstm", "gru")
"""Supported recurrent cells."""

RecurrentState = tuple[Tensor, ...]
"""Per-layer hidden state: ``(h, c)`` of shape (L, B, H) each for an LSTM, ``(h,)`` for a GRU."""


class RecurrentCore(nn.Module):
    """Stacked recurrent network, usable over a window or one step at a time.

    Args:
        input_size: features per time step.
        hidden_size: units per layer.
        num_layers: stacked layers.
        rnn_type: ``"lstm"`` or ``"gru"``.
    """

    def __init__(self, input_size: int, hidden_size: int, num_layers: int, rnn_type: str = "lstm") -> None:
        super().__init__()
        if rnn_type not in RNN_TYPES:
            raise ValueError(f"rnn_type must be one of {RNN_TYPES}, got {rnn_type!r}")
        self.rnn_type = rnn_type
        self.hidden_size = hidden_size
        self.num_layers = num_layers
        rnn_cls = nn.LSTM if rnn_type == "lstm" else nn.GRU
        self.rnn = rnn_cls(input_size, hidden_size, num_layers=num_layers, batch_first=True)

    def forward(self, x: Tensor, state: RecurrentState | None = None) -> tuple[Tensor, RecurrentState]:
        """Run over a whole window.

        Args:
            x: (B, T, input_size).
            state: initial state, zeros when None.

        Returns:
            (B, T, hidden_size) top-layer outputs and the final state.
        """
        h0 = state[0] if state is not None and self.rnn_type == "gru" else state  # a GRU takes h alone
        out, final = self.rnn(x, h0)  # (B, T, H)
        return out, (final if isinstance(final, tuple) else (final,))

    def initial_state(self, batch_size: int, device: torch.device, dtype: torch.dtype) -> RecurrentState:
        """Zero state for ``batch_size`` sequences."""
        shape = (self.num_layers, batch_size, self.hidden_size)
        n = 2 if self.rnn_type == "lstm" else 1
        return tuple(torch.zeros(shape, device=device, dtype=dtype) for _ in range(n))

    def step(self, x: Tensor, state: RecurrentState) -> tuple[Tensor, RecurrentState]:
        """Advance every layer by one step with the cell kernels.

        Args:
            x: (B, input_size) inputs of this step.
            state: the current state (see :data:`RecurrentState`).

        Returns:
            (B, hidden_size) top-layer output and the new state.
        """
        new_h, new_c = [], []
        inp = x  # (B, D)
        for layer in range(self.num_layers):
            weights = [getattr(self.rnn, f"{name}_l{layer}") for name in ("weight_ih", "weight_hh")]
            biases = [getattr(self.rnn, f"{name}_l{layer}") for name in ("bias_ih", "bias_hh")]
            if self.rnn_type == "lstm":
                h, c = torch.lstm_cell(inp, (state[0][layer], state[1][layer]), *weights, *biases)
                new_c.append(c)
            else:
                h = torch.gru_cell(inp, state[0][layer], *weights, *biases)
            new_h.append(h)
            inp = h  # (B, H)
        if self.rnn_type == "lstm":
            return inp, (torch.stack(new_h), torch.stack(new_c))
        return inp, (torch.stack(new_h),)
