"""action_head="gaussian": a fixed-std Gaussian per normalized action dimension for GCBC and LMP (the
squared-error loss in likelihood form); the discretized-logistic mixture stays the default."""

import math

import pytest
import torch
from lerobot.policies.factory import make_policy, make_pre_post_processors

from lerobot_play.datasets.features import OBS_ENV_STATE, OBS_GOAL, OBS_STATE
from lerobot_play.policies.common.discretized_logistic import DiscretizedLogisticHead
from lerobot_play.policies.common.gaussian_head import FixedScaleGaussian, GaussianHead
from lerobot_play.policies.gcbc import GCBCConfig
from lerobot_play.policies.lmp import LMPConfig

GOAL = {
    "device": "cpu",
    "push_to_hub": False,
    "decoder_hidden_size": 16,
    "decoder_num_layers": 1,
    "window_min_length": 8,
    "action_head": "gaussian",
    "action_std": 0.2,
}
LMP = {**GOAL, "latent_dim": 4, "posterior_hidden_size": 8, "prior_hidden_size": 8, "prior_num_layers": 1}


def test_log_prob_is_the_normal_density():
    means = torch.tensor([[0.1, -0.5, 0.9]])
    dist = FixedScaleGaussian(means=means, std=0.3)
    x = torch.tensor([[0.0, -0.2, 1.0]])
    expected = torch.distributions.Normal(means, 0.3).log_prob(x)
    torch.testing.assert_close(dist.log_prob(x), expected)
    # the NLL is the squared error over 2 std^2 plus a constant
    nll = -dist.log_prob(x)
    torch.testing.assert_close(nll - nll.min(), ((x - means) ** 2 - ((x - means) ** 2).min()) / (2 * 0.09))


def test_sampling_has_the_mean_and_the_tempered_std():
    dist = FixedScaleGaussian(means=torch.full((20000, 2), 0.2), std=0.1)
    g = torch.Generator().manual_seed(0)
    for temperature in (1.0, 0.5):
        x = dist.sample(temperature, generator=g)
        assert abs(x.mean().item() - 0.2) < 0.003
        assert abs(x.std().item() - 0.1 * temperature) < 0.003
    edge = FixedScaleGaussian(means=torch.full((1000, 1), 0.95), std=0.2).sample(generator=g)
    assert edge.max() <= 1.0 and (edge == 1.0).any()  # clipped to the action range
    assert torch.equal(dist.select("mean"), dist.select("mode"))
    assert torch.equal(FixedScaleGaussian(torch.tensor([1.5, -0.3]), 0.1).mean(), torch.tensor([1.0, -0.3]))


def test_bad_values_name_what_was_expected():
    with pytest.raises(ValueError, match="std must be > 0, got 0.0"):
        FixedScaleGaussian(torch.zeros(2), 0.0)
    with pytest.raises(ValueError, match="temperature must be > 0, got 0"):
        FixedScaleGaussian(torch.zeros(2), 0.1).sample(0)
    with pytest.raises(
        ValueError, match=r"action selection mode must be one of \('sample', 'mode', 'mean'\)"
    ):
        FixedScaleGaussian(torch.zeros(2), 0.1).select("median")
    with pytest.raises(ValueError, match=r"GCBCConfig.action_head must be one of \('logistic', 'gaussian'\)"):
        GCBCConfig(action_head="mdn")
    with pytest.raises(ValueError, match=r"LMPConfig.action_std must be > 0, got 0.0"):
        LMPConfig(action_head="gaussian", action_std=0.0)
    assert GCBCConfig().action_head == "logistic" and LMPConfig().action_head == "logistic"


def _policy(play_dataset, config):
    torch.manual_seed(0)
    return make_policy(config, ds_meta=play_dataset.meta)


def test_gcbc_learns_the_mean_action_and_round_trips(play_dataset, tmp_path):
    policy = _policy(play_dataset, GCBCConfig(**GOAL, action_selection="mean"))
    assert isinstance(policy.decoder.head, GaussianHead)
    assert not any(isinstance(m, DiscretizedLogisticHead) for m in policy.modules())
    pre, _ = make_pre_post_processors(policy.config, dataset_stats=play_dataset.meta.stats)
    batch = pre(next(iter(torch.utils.data.DataLoader(play_dataset, batch_size=8, shuffle=False))))
    opt = torch.optim.Adam(policy.parameters(), lr=3e-3)
    losses = []
    for _ in range(60):  # the same windows every step: the loss must fall
        torch.manual_seed(1)
        loss, info = policy.forward(batch)
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(loss.item())
    assert losses[-1] < 0.5 * losses[0], losses[::10]
    # the loss is the NLL of N(mu, 0.2^2) per dim, summed over the 8 dims: >= 8 * (log 0.2 + log(2 pi) / 2)
    assert losses[-1] > 8 * (math.log(0.2) + 0.5 * math.log(2 * math.pi))
    policy.eval()
    policy.save_pretrained(tmp_path)
    loaded = type(policy).from_pretrained(tmp_path).eval()
    assert loaded.config.action_head == "gaussian" and loaded.decoder.head.std == 0.2
    table = policy.window_source.table
    obs = {k: table.columns[k][40:43] for k in (OBS_STATE, OBS_ENV_STATE)}
    obs[OBS_GOAL] = torch.cat([table.columns[OBS_STATE][60:63], table.columns[OBS_ENV_STATE][60:63]], dim=-1)
    policy.reset()
    loaded.reset()
    torch.testing.assert_close(loaded.select_action(obs), policy.select_action(obs))


def test_lmp_trains_with_the_gaussian_head(play_dataset):
    policy = _policy(play_dataset, LMPConfig(**LMP))
    assert isinstance(policy.model.decoder.head, GaussianHead)
    pre, _ = make_pre_post_processors(policy.config, dataset_stats=play_dataset.meta.stats)
    batch = pre(next(iter(torch.utils.data.DataLoader(play_dataset, batch_size=4, shuffle=False))))
    loss, info = policy.forward(batch)
    loss.backward()
    assert torch.isfinite(loss) and policy.model.decoder.head.proj.weight.grad.abs().sum() > 0
    policy.eval().reset()
    table = policy.window_source.table
    obs = {k: table.columns[k][40:42] for k in (OBS_STATE, OBS_ENV_STATE)}
    obs[OBS_GOAL] = torch.cat([obs[OBS_STATE], obs[OBS_ENV_STATE]], dim=-1)
    action = policy.select_action(obs)
    assert action.shape == (2, 8) and action.abs().max() <= 1.0
