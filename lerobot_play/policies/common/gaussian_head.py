"""``action_head="gaussian"``: a unimodal Gaussian action head of fixed spread, for the goal policies.

The paper's head (:mod:`~lerobot_play.policies.common.discretized_logistic`) learns a mixture and every
component's scale. At CPU budgets (1,000-1,500 optimizer steps) a learned scale lets the likelihood shrink
the spread on the many frames where the scripted operator holds still and give the moving frames little
weight, and the closed-loop policy suffers: on DART demonstrations a per-step MLP trained for 1,500 steps
succeeds 10-11/90 with a squared-error loss, 0/90 with the 10-component discretized logistic and 0/90 with a
Gaussian of learned scale (``docs/results/decoder_and_head.md``). This head is the squared-error loss in
likelihood form: each normalized action dimension is ``N(mu, action_std^2)`` with ``action_std`` a fixed
config value, so the NLL is ``0.5 ((a - mu) / action_std)^2`` plus a constant, the mean is what is learnt,
and sampling (``mu + temperature * action_std * eps``, clipped to ``[-1, 1]``) still gives a stochastic
policy. Not in the paper; the default stays the discretized logistic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch
from torch import Tensor, nn

from lerobot_play.policies.common.discretized_logistic import SELECTION_MODES

ACTION_HEADS = ("logistic", "gaussian")
"""Goal-policy action heads: the paper's discretized-logistic mixture, or a fixed-std Gaussian."""


@dataclass
class FixedScaleGaussian:
    """Independent Gaussians of one fixed std over normalized action dimensions.

    Attributes:
        means: (..., A) locations in normalized action units.
        std: the std of every dimension (normalized units, > 0).
    """

    means: Tensor
    std: float

    def __post_init__(self) -> None:
        if not self.std > 0:
            raise ValueError(f"std must be > 0, got {self.std}")

    def log_prob(self, x: Tensor) -> Tensor:
        """Log-density of normalized actions ``x`` (..., A), per dimension: (..., A)."""
        z = (x - self.means) / self.std
        return -0.5 * z * z - math.log(self.std) - 0.5 * math.log(2.0 * math.pi)

    def mean(self) -> Tensor:
        """(..., A) the means, clipped to the action range [-1, 1]."""
        return self.means.clamp(-1.0, 1.0)

    def mode(self) -> Tensor:
        """The most probable action, the mean: (..., A)."""
        return self.mean()

    def sample(self, temperature: float = 1.0, generator: torch.Generator | None = None) -> Tensor:
        """A draw ``mu + temperature * std * eps`` clipped to [-1, 1]: (..., A)."""
        if temperature <= 0:
            raise ValueError(f"temperature must be > 0, got {temperature}")
        eps = torch.randn(
            self.means.shape, generator=generator, device=self.means.device, dtype=self.means.dtype
        )
        return (self.means + (temperature * self.std) * eps).clamp(-1.0, 1.0)

    def select(self, mode: str, temperature: float = 1.0, generator: torch.Generator | None = None) -> Tensor:
        """An action (..., A) chosen by ``mode`` (one of :data:`SELECTION_MODES`)."""
        if mode == "sample":
            return self.sample(temperature, generator)
        if mode in ("mode", "mean"):
            return self.mean()
        raise ValueError(f"action selection mode must be one of {SELECTION_MODES}, got {mode!r}")


class GaussianHead(nn.Module):
    """Linear map from features to a :class:`FixedScaleGaussian` over ``action_dim`` dimensions.

    Args:
        in_features: size of the input feature vector.
        action_dim: number of action dimensions ``A``.
        std: the fixed std (normalized action units).
    """

    def __init__(self, in_features: int, action_dim: int, std: float) -> None:
        super().__init__()
        if not std > 0:
            raise ValueError(f"std must be > 0, got {std}")
        self.action_dim = action_dim
        self.std = float(std)
        self.proj = nn.Linear(in_features, action_dim)

    def forward(self, features: Tensor) -> FixedScaleGaussian:
        """Map (..., F) features to a Gaussian over (..., A); the projection runs in float32."""
        with torch.autocast(device_type=features.device.type, enabled=False):
            means = self.proj(features.float())  # (..., A)
        return FixedScaleGaussian(means=means, std=self.std)
