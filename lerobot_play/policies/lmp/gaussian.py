"""Diagonal Gaussians over the latent plan z, and their closed-form KL divergence.

LMP's plan recognition (posterior q(z | tau)) and plan proposal (prior p(z | s_0, s_g)) each output a
diagonal Gaussian; the loss holds KL(q || p) in closed form, summed over latent dims:

    KL = sum_i [ log(sigma_p,i / sigma_q,i) + (sigma_q,i^2 + (mu_q,i - mu_p,i)^2) / (2 sigma_p,i^2) - 1/2 ].
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F  # noqa: N812
from torch import Tensor, nn

MIN_STD = 1e-4
"""Floor on a latent standard deviation (keeps log sigma and 1 / sigma^2 finite)."""


@dataclass
class DiagonalGaussian:
    """A batch of diagonal Gaussians.

    Attributes:
        mean: (B, Z) means.
        std: (B, Z) standard deviations, > 0.
    """

    mean: Tensor
    std: Tensor

    def __post_init__(self) -> None:
        if self.mean.shape != self.std.shape:
            raise ValueError(
                f"mean and std must share a shape, got {tuple(self.mean.shape)} and {tuple(self.std.shape)}"
            )

    def rsample(self, generator: torch.Generator | None = None) -> Tensor:
        """A reparameterized draw (B, Z): mean + std * eps, eps ~ N(0, I)."""
        eps = torch.randn(
            self.mean.shape, generator=generator, device=self.mean.device, dtype=self.mean.dtype
        )
        return self.mean + self.std * eps

    def kl_to(self, other: DiagonalGaussian) -> Tensor:
        """KL(self || other) per batch element, summed over latent dims: (B,)."""
        var_ratio = (self.std / other.std).pow(2)  # (B, Z)
        mean_term = ((self.mean - other.mean) / other.std).pow(2)  # (B, Z)
        return 0.5 * (var_ratio + mean_term - 1.0 - torch.log(var_ratio)).sum(dim=-1)  # (B,)


class GaussianHead(nn.Module):
    """Linear map from features to a :class:`DiagonalGaussian` (std = softplus(raw) + MIN_STD).

    Args:
        in_features: size of the input feature vector.
        latent_dim: width of z.
    """

    def __init__(self, in_features: int, latent_dim: int) -> None:
        super().__init__()
        self.latent_dim = latent_dim
        self.proj = nn.Linear(in_features, 2 * latent_dim)

    def forward(self, features: Tensor) -> DiagonalGaussian:
        """(B, F) features -> Gaussian over (B, Z); parameters are computed in float32."""
        mean, raw_std = self.proj(features).float().chunk(2, dim=-1)  # (B, Z) each
        return DiagonalGaussian(mean=mean, std=F.softplus(raw_std) + MIN_STD)
