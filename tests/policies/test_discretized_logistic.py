"""The mixture of discretized logistics, checked against an independent float64 numpy computation."""

import math

import numpy as np
import pytest
import torch

from lerobot_play.policies.common.discretized_logistic import (
    DiscretizedLogisticHead,
    DiscretizedLogisticMixture,
    bin_centers,
    quantize,
)

NUM_BINS = 256


def _numpy_bin_probs(logits, means, log_scales, num_bins=NUM_BINS):
    """Brute force: mass of every bin interval under every logistic, in float64, weights by softmax."""
    logits, means, scales = (np.asarray(x, np.float64) for x in (logits, means, np.exp(log_scales)))
    centres = np.linspace(-1.0, 1.0, num_bins)
    half = 1.0 / (num_bins - 1)
    edges = np.concatenate([[-np.inf], centres[:-1] + half, [np.inf]])  # (N + 1,)

    def cdf(x):
        z = (x[None, :] - means[..., None]) / scales[..., None]  # (A, K, N+1)
        return 0.5 * (1.0 + np.tanh(0.5 * z))  # logistic CDF without overflow

    mass = np.diff(cdf(edges), axis=-1)  # (A, K, N)
    weights = np.exp(logits - logits.max(-1, keepdims=True))
    weights /= weights.sum(-1, keepdims=True)
    return np.einsum("ak,akn->an", weights, mass)  # (A, N)


def _random_params(seed, action_dim=3, k=4):
    g = torch.Generator().manual_seed(seed)
    logits = torch.randn(action_dim, k, generator=g)
    means = torch.rand(action_dim, k, generator=g) * 2.4 - 1.2  # some centres beyond the edges
    log_scales = torch.rand(action_dim, k, generator=g) * 4.0 - 5.0  # scales 0.007 .. 0.37
    return logits, means, log_scales


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_bin_probabilities_match_brute_force(seed):
    logits, means, log_scales = _random_params(seed)
    dist = DiscretizedLogisticMixture(logits, means, log_scales, NUM_BINS)
    got = dist.bin_log_probs().exp().double().numpy()
    want = _numpy_bin_probs(logits.numpy(), means.numpy(), log_scales.numpy())
    np.testing.assert_allclose(got, want, atol=2e-6, rtol=1e-4)
    np.testing.assert_allclose(dist.bin_probs().double().numpy(), want, atol=2e-6)  # the fast path
    # log_prob of actual actions (continuous values snap to their bin) agrees as well
    x = torch.rand(50, 3, generator=torch.Generator().manual_seed(seed)) * 2.2 - 1.1
    lp = DiscretizedLogisticMixture(
        logits.expand(50, 3, 4), means.expand(50, 3, 4), log_scales.expand(50, 3, 4)
    )
    bins = quantize(x, NUM_BINS).numpy()
    want_lp = np.log(np.take_along_axis(want[None].repeat(50, 0), bins[..., None], axis=-1)[..., 0])
    np.testing.assert_allclose(lp.log_prob(x).double().numpy(), want_lp, atol=1e-4, rtol=1e-4)


def test_bins_sum_to_one_even_for_extreme_parameters():
    means = torch.tensor([[-5.0, 0.0, 0.3, 5.0]])
    log_scales = torch.tensor([[-7.0, -7.0, 2.0, -1.0]])
    for k in range(4):  # one component at a time, then the mixture
        dist = DiscretizedLogisticMixture(torch.zeros(1, 1), means[:, k : k + 1], log_scales[:, k : k + 1])
        probs = dist.bin_log_probs().exp().double()
        assert torch.isfinite(dist.bin_log_probs()).all() or k == 1  # a -inf far from a tiny spike is exact
        assert probs.sum().item() == pytest.approx(1.0, abs=1e-5)
    mixture = DiscretizedLogisticMixture(torch.zeros(1, 4), means, log_scales)
    assert mixture.bin_log_probs().exp().double().sum().item() == pytest.approx(1.0, abs=1e-5)


def test_edge_bins_hold_the_tails():
    half = 1.0 / (NUM_BINS - 1)
    mean, scale = -1.3, 0.05  # most mass below -1: it must all land in bin 0
    dist = DiscretizedLogisticMixture(
        torch.zeros(1, 1), torch.tensor([[mean]]), torch.tensor([[math.log(scale)]])
    )
    probs = dist.bin_log_probs().exp()[0].double()
    cdf = 1.0 / (1.0 + math.exp(-((-1.0 + half) - mean) / scale))
    assert probs[0].item() == pytest.approx(cdf, rel=1e-5)
    assert probs[0].item() > 0.9
    # mirrored: the last bin takes everything above its lower edge
    dist = DiscretizedLogisticMixture(
        torch.zeros(1, 1), torch.tensor([[-mean]]), torch.tensor([[math.log(scale)]])
    )
    assert dist.bin_log_probs().exp()[0, -1].item() == pytest.approx(cdf, rel=1e-5)


def test_a_narrow_component_puts_its_mass_in_its_own_bin():
    centre = bin_centers(NUM_BINS)[100]
    dist = DiscretizedLogisticMixture(torch.zeros(1, 1), centre.view(1, 1), torch.full((1, 1), -7.0))
    log_probs = dist.bin_log_probs()[0]
    assert log_probs.argmax().item() == 100
    half, scale = 1.0 / (NUM_BINS - 1), math.exp(-7.0)
    assert log_probs[100].exp().item() == pytest.approx(math.tanh(0.5 * half / scale), rel=1e-5)  # 2s(h/s)-1
    assert torch.isfinite(dist.log_prob(centre.view(1))).all()


def test_sampling_reproduces_the_bin_distribution():
    logits, means, log_scales = _random_params(seed=3, action_dim=2, k=3)
    dist = DiscretizedLogisticMixture(logits, means, log_scales)
    n = 200_000
    batch = DiscretizedLogisticMixture(*(t.expand(n, 2, 3) for t in (logits, means, log_scales)))
    samples = batch.sample(generator=torch.Generator().manual_seed(0))  # (n, 2)
    assert torch.allclose(samples, bin_centers(NUM_BINS)[quantize(samples, NUM_BINS)])  # exact bin centres
    probs = dist.bin_log_probs().exp().double().numpy()
    for a in range(2):
        counts = np.bincount(quantize(samples[:, a], NUM_BINS).numpy(), minlength=NUM_BINS)
        expected = probs[a] * n
        keep = expected >= 5.0  # pool the rare bins into one cell
        obs = np.append(counts[keep], counts[~keep].sum())
        exp = np.append(expected[keep], expected[~keep].sum())
        chi2 = ((obs - exp) ** 2 / np.maximum(exp, 1e-12)).sum()
        dof = len(obs) - 1
        critical = dof * (1 - 2 / (9 * dof) + 3.09 * math.sqrt(2 / (9 * dof))) ** 3  # p = 0.001
        assert chi2 < critical, f"dim {a}: chi2 {chi2:.1f} >= {critical:.1f} with {dof} dof"


def test_temperature_concentrates_samples_and_deterministic_modes():
    logits, means, log_scales = _random_params(seed=4, action_dim=2, k=3)
    n = 20_000
    batch = DiscretizedLogisticMixture(*(t.expand(n, 2, 3) for t in (logits, means, log_scales)))
    hot = batch.sample(1.0, torch.Generator().manual_seed(1))
    cold = batch.sample(0.05, torch.Generator().manual_seed(1))
    dist = DiscretizedLogisticMixture(logits, means, log_scales)
    mode = dist.mode()
    assert ((cold - mode).abs().mean(0) < (hot - mode).abs().mean(0)).all()
    probs = _numpy_bin_probs(logits.numpy(), means.numpy(), log_scales.numpy())
    centres = np.linspace(-1, 1, NUM_BINS)
    np.testing.assert_allclose(dist.mean().numpy(), probs @ centres, atol=1e-5)
    np.testing.assert_allclose(dist.mode().numpy(), centres[probs.argmax(-1)], atol=1e-6)
    assert torch.equal(dist.select("mode"), dist.select("mode"))
    with pytest.raises(ValueError, match="temperature must be > 0, got 0"):
        dist.sample(0.0)
    with pytest.raises(ValueError, match="'best'"):
        dist.select("best")


def test_head_shapes_and_gradients():
    head = DiscretizedLogisticHead(in_features=16, action_dim=8, num_components=5)
    features = torch.randn(4, 7, 16, requires_grad=True)
    dist = head(features)
    assert dist.means.shape == (4, 7, 8, 5)
    nll = -dist.log_prob(torch.rand(4, 7, 8) * 2 - 1).sum()
    nll.backward()
    assert torch.isfinite(features.grad).all() and features.grad.abs().sum() > 0
    assert (dist.log_scales >= head.log_scale_min).all()


def test_head_keeps_float32_parameters_under_bf16_autocast():
    torch.manual_seed(0)
    head = DiscretizedLogisticHead(in_features=16, action_dim=2, num_components=3)
    features = torch.randn(5, 16)
    with torch.autocast("cpu", dtype=torch.bfloat16):
        dist = head(features.bfloat16())
    assert dist.means.dtype == torch.float32
    torch.testing.assert_close(dist.means, head(features.bfloat16().float()).means)
