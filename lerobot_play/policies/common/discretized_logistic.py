"""Mixture of discretized logistics over a fixed grid of bins (Salimans et al. 2017, PixelCNN++).

Every action dimension gets its own mixture of ``K`` logistic distributions, discretized onto
``num_bins`` equally spaced bin centres spanning ``[-1, 1]``. The policies feed this head *normalized*
actions: the stock LeRobot ``MIN_MAX`` normalizer maps each action dimension's dataset range
``[stats["action"]["min"], stats["action"]["max"]]`` onto ``[-1, 1]``, so bin 0 is the dataset minimum,
bin ``num_bins - 1`` the maximum, and the unnormalizer maps sampled bin centres back to real units.

The likelihood is exact. Bin ``k`` with centre ``c_k`` covers ``[c_k - h, c_k + h)`` with
``h = 1 / (num_bins - 1)``, except that bin 0 extends to ``-inf`` and the last bin to ``+inf`` (the edge
bins hold the tails), so the ``num_bins`` probabilities of every component sum to one. Bin masses are
differences of logistic CDFs computed in log space without cancellation:

    log(sigmoid(a) - sigmoid(b)) = a + log(-expm1(b - a)) - softplus(a) - softplus(b),   a > b.

Sampling draws a component (logits / temperature), draws a continuous logistic value (scale *
temperature), and snaps it to its bin, which samples the discretized mixture exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F  # noqa: N812
from torch import Tensor, nn

DEFAULT_NUM_BINS = 256
"""Bins per action dimension in the paper (8-bit actions)."""

DEFAULT_LOG_SCALE_MIN = -7.0
"""Lower bound on a component's log-scale (PixelCNN++); keeps densities finite."""

_UNIFORM_EPS = 1e-5
"""Uniform draws are kept in [eps, 1 - eps] so the logistic inverse CDF stays finite."""

SELECTION_MODES = ("sample", "mode", "mean")
"""How an action is chosen from the distribution: a random draw, the most probable bin, or the mean."""


def bin_centers(num_bins: int, device: torch.device | None = None) -> Tensor:
    """The ``num_bins`` bin centres, equally spaced on ``[-1, 1]`` (both ends included)."""
    return index_to_value(torch.arange(num_bins, device=device), num_bins)


def index_to_value(index: Tensor, num_bins: int, dtype: torch.dtype = torch.float32) -> Tensor:
    """Centre of bin ``index`` on [-1, 1]."""
    return index.to(dtype) * (2.0 / (num_bins - 1)) - 1.0


def quantize(x: Tensor, num_bins: int) -> Tensor:
    """Index (int64) of the bin whose centre is nearest to ``x``; values outside [-1, 1] go to the edges."""
    scaled = (x.clamp(-1.0, 1.0) + 1.0) * (0.5 * (num_bins - 1))
    return scaled.round().long().clamp(0, num_bins - 1)


def log_sigmoid_diff(a: Tensor, b: Tensor) -> Tensor:
    """``log(sigmoid(a) - sigmoid(b))`` for ``a > b``, accurate for any magnitude of ``a`` and ``b``."""
    return a + torch.log(-torch.expm1(b - a)) - F.softplus(a) - F.softplus(b)


@dataclass
class DiscretizedLogisticMixture:
    """A batch of per-dimension mixtures of discretized logistics.

    Attributes:
        logits: (..., A, K) unnormalized mixture weights.
        means: (..., A, K) component locations in normalized action units.
        log_scales: (..., A, K) component log-scales, already clamped from below.
        num_bins: number of bins on [-1, 1].
    """

    logits: Tensor
    means: Tensor
    log_scales: Tensor
    num_bins: int = DEFAULT_NUM_BINS

    def __post_init__(self) -> None:
        if not self.logits.shape == self.means.shape == self.log_scales.shape:
            raise ValueError(
                f"logits, means and log_scales must share a shape, got {tuple(self.logits.shape)}, "
                f"{tuple(self.means.shape)} and {tuple(self.log_scales.shape)}"
            )
        if self.num_bins < 2:
            raise ValueError(f"num_bins must be >= 2, got {self.num_bins}")

    @property
    def half_bin(self) -> float:
        """Half the width of an interior bin in normalized units."""
        return 1.0 / (self.num_bins - 1)

    def _component_log_mass(self, bins: Tensor, means: Tensor, log_scales: Tensor) -> Tensor:
        """Log-probability of bin indices ``bins`` under logistics ``(means, log_scales)`` (broadcast)."""
        centre = index_to_value(bins, self.num_bins, means.dtype)
        inv_scale = torch.exp(-log_scales)
        upper = (centre + self.half_bin - means) * inv_scale
        lower = (centre - self.half_bin - means) * inv_scale
        interior = log_sigmoid_diff(upper, lower)
        first = -F.softplus(-upper)  # log CDF(upper): bin 0 takes the lower tail
        last = -F.softplus(lower)  # log (1 - CDF(lower)): the last bin takes the upper tail
        out = torch.where(bins == 0, first, interior)
        return torch.where(bins == self.num_bins - 1, last, out)

    def log_prob_bins(self, bins: Tensor) -> Tensor:
        """Exact log-probability of integer bin indices.

        Args:
            bins: (..., A) int64 bin indices in ``[0, num_bins)``.

        Returns:
            (..., A) log-probability of each dimension's bin (sum over A for the joint).
        """
        comp = self._component_log_mass(bins.unsqueeze(-1), self.means, self.log_scales)  # (..., A, K)
        return torch.logsumexp(comp + torch.log_softmax(self.logits, dim=-1), dim=-1)  # (..., A)

    def log_prob(self, x: Tensor) -> Tensor:
        """Exact log-probability of the bins that normalized actions ``x`` (..., A) fall into: (..., A)."""
        return self.log_prob_bins(quantize(x, self.num_bins))

    def bin_log_probs(self) -> Tensor:
        """Log-probability of every bin: (..., A, num_bins); ``exp`` sums to one over the last axis."""
        bins = torch.arange(self.num_bins, device=self.means.device).unsqueeze(-1)  # (N, 1)
        means, log_scales = self.means.unsqueeze(-2), self.log_scales.unsqueeze(-2)  # (..., A, 1, K)
        comp = self._component_log_mass(bins, means, log_scales)  # (..., A, N, K)
        weights = torch.log_softmax(self.logits, dim=-1).unsqueeze(-2)  # (..., A, 1, K)
        return torch.logsumexp(comp + weights, dim=-1)  # (..., A, N)

    def bin_probs(self) -> Tensor:
        """Probability of every bin, (..., A, num_bins), from CDF differences at the bin edges.

        Cheaper than :meth:`bin_log_probs` (one sigmoid per edge) and exact up to float rounding, but in
        probability space: use it for the mode and the mean, not for log-likelihoods of rare bins.
        """
        inner = index_to_value(torch.arange(self.num_bins - 1, device=self.means.device), self.num_bins)
        edges = inner + self.half_bin  # (N - 1,) upper edges of bins 0 .. N-2
        z = (edges - self.means.unsqueeze(-1)) * torch.exp(-self.log_scales).unsqueeze(-1)  # (..., A, K, N-1)
        cdf = F.pad(torch.sigmoid(z), (1, 0), value=0.0)  # (..., A, K, N): CDF at each bin's lower edge
        upper = F.pad(cdf[..., 1:], (0, 1), value=1.0)  # CDF at each bin's upper edge (+inf for the last)
        weights = torch.softmax(self.logits, dim=-1).unsqueeze(-2)  # (..., A, 1, K)
        return (weights @ (upper - cdf)).squeeze(-2)  # (..., A, N): mixture over the components

    def mode(self) -> Tensor:
        """Centre of the most probable bin of each dimension: (..., A)."""
        index = self.bin_probs().argmax(dim=-1)  # (..., A)
        return index_to_value(index, self.num_bins, self.means.dtype)

    def mean(self) -> Tensor:
        """Mean of the discretized mixture (probability-weighted bin centres): (..., A)."""
        probs = self.bin_probs()  # (..., A, N)
        return probs @ bin_centers(self.num_bins, self.means.device).to(probs.dtype)

    def sample(self, temperature: float = 1.0, generator: torch.Generator | None = None) -> Tensor:
        """Draw bin centres (..., A) in normalized units.

        Args:
            temperature: > 0; divides the mixture logits and multiplies the logistic scales. 1 samples the
                model's distribution; smaller values concentrate on likely bins.
            generator: optional torch generator for reproducible draws.
        """
        if temperature <= 0:
            raise ValueError(f"temperature must be > 0, got {temperature}")
        logits = self.logits / temperature
        gumbel_u = torch.rand(logits.shape, generator=generator, device=logits.device, dtype=logits.dtype)
        gumbel = -torch.log(-torch.log(gumbel_u.clamp(_UNIFORM_EPS, 1.0 - _UNIFORM_EPS)))
        component = (logits + gumbel).argmax(dim=-1, keepdim=True)  # (..., A, 1)
        mean = self.means.gather(-1, component).squeeze(-1)  # (..., A)
        scale = self.log_scales.gather(-1, component).squeeze(-1).exp() * temperature  # (..., A)
        u = torch.rand(mean.shape, generator=generator, device=mean.device, dtype=mean.dtype)
        u = u.clamp(_UNIFORM_EPS, 1.0 - _UNIFORM_EPS)
        continuous = mean + scale * (torch.log(u) - torch.log1p(-u))  # logistic inverse CDF
        return index_to_value(quantize(continuous, self.num_bins), self.num_bins, mean.dtype)

    def select(self, mode: str, temperature: float = 1.0, generator: torch.Generator | None = None) -> Tensor:
        """An action (..., A) chosen by ``mode`` (one of :data:`SELECTION_MODES`)."""
        if mode == "sample":
            return self.sample(temperature, generator)
        if mode == "mode":
            return self.mode()
        if mode == "mean":
            return self.mean()
        raise ValueError(f"action selection mode must be one of {SELECTION_MODES}, got {mode!r}")


class DiscretizedLogisticHead(nn.Module):
    """Linear map from features to a :class:`DiscretizedLogisticMixture` over ``action_dim`` dimensions.

    Args:
        in_features: size of the input feature vector.
        action_dim: number of action dimensions ``A``.
        num_components: mixture components ``K`` per dimension.
        num_bins: bins per dimension on [-1, 1].
        log_scale_min: lower clamp on the log-scales.
    """

    def __init__(
        self,
        in_features: int,
        action_dim: int,
        num_components: int,
        num_bins: int = DEFAULT_NUM_BINS,
        log_scale_min: float = DEFAULT_LOG_SCALE_MIN,
    ) -> None:
        super().__init__()
        self.action_dim = action_dim
        self.num_components = num_components
        self.num_bins = num_bins
        self.log_scale_min = log_scale_min
        self.proj = nn.Linear(in_features, 3 * action_dim * num_components)
        self._init_means()

    def _init_means(self) -> None:
        """Spread initial component means over [-1, 1] so components start distinct."""
        k = self.num_components
        with torch.no_grad():
            bias = self.proj.bias.view(3, self.action_dim, k)
            bias[1].copy_(torch.linspace(-0.8, 0.8, k) if k > 1 else torch.zeros(1))
            bias[2].fill_(-2.0)  # initial scale ~0.14 of the normalized range

    def forward(self, features: Tensor) -> DiscretizedLogisticMixture:
        """Map (..., F) features to a mixture over (..., A).

        The projection runs in float32 even under bf16/fp16 autocast: a bf16 mean has ~3 significant
        digits, about half a bin of the 256-bin grid.
        """
        with torch.autocast(device_type=features.device.type, enabled=False):
            params = self.proj(features.float())  # (..., 3*A*K)
        params = params.view(*features.shape[:-1], 3, self.action_dim, self.num_components)
        logits, means, log_scales = params.unbind(dim=-3)  # each (..., A, K)
        return DiscretizedLogisticMixture(
            logits=logits,
            means=means,
            log_scales=log_scales.clamp(min=self.log_scale_min),
            num_bins=self.num_bins,
        )
