"""input_skip_size: an MLP of the decoder's step input joins the recurrent features at the head, the same in
training and in acting, for all three policy types; off by default."""

import pytest
import torch
from lerobot.policies.factory import make_policy, make_pre_post_processors

from lerobot_play.datasets.features import OBS_ENV_STATE, OBS_GOAL, OBS_STATE
from lerobot_play.policies.common.input_skip import InputSkip
from lerobot_play.policies.gcbc import GCBCConfig
from lerobot_play.policies.lmp import LMPConfig
from lerobot_play.policies.play_bc import PlayBCConfig

BASE = {"num_mixture_components": 3, "device": "cpu", "push_to_hub": False, "input_skip_size": 24}
PLAY_BC = {**BASE, "decoder_hidden_size": 16}
GOAL = {**BASE, "decoder_hidden_size": 16, "decoder_num_layers": 1, "window_min_length": 8}


def _policy(play_dataset, config):
    torch.manual_seed(0)
    return make_policy(config, ds_meta=play_dataset.meta).eval()


def _frames(policy, start, length):
    table = policy.frame_table if hasattr(policy, "frame_table") else policy.window_source.table
    rows = torch.arange(start, start + length)
    return table, {key: col[rows].unsqueeze(0) for key, col in table.columns.items()}


@pytest.mark.parametrize("delta", [False, True])
def test_play_bc_acting_step_by_step_equals_the_training_pass(play_dataset, delta):
    policy = _policy(play_dataset, PlayBCConfig(**PLAY_BC, state_delta_input=delta, action_selection="mean"))
    skip = policy.model.skip
    assert isinstance(skip, InputSkip) and skip.mlp[0].in_features == 19 * (2 if delta else 1)
    assert policy.model.head.proj.in_features == 16 + (19 if delta else 0) + 24
    _, frames = _frames(policy, start=45, length=10)  # episode 2 from its first frame
    x = policy._state_input(frames, window=True)
    expected = policy.model(x, previous=x[:, 0]).mean()[0]
    policy.reset()
    acted = [policy.select_action({k: v[:, t] for k, v in frames.items()})[0] for t in range(10)]
    torch.testing.assert_close(torch.stack(acted), expected, atol=1e-5, rtol=1e-5)
    with torch.no_grad():  # the skip path is really used: silencing it changes the actions
        skip.mlp[2].weight.zero_()
        skip.mlp[2].bias.zero_()
    assert not torch.allclose(policy.model(x, previous=x[:, 0]).mean()[0], expected)


def test_gcbc_acting_equals_the_training_window(play_dataset):
    policy = _policy(play_dataset, GCBCConfig(**GOAL, replan_every=6, action_selection="mean"))
    table, frames = _frames(policy, start=45, length=6)
    goal = torch.cat([table.columns[OBS_STATE][60], table.columns[OBS_ENV_STATE][60]]).unsqueeze(0)
    policy.reset()
    acted = [
        policy.select_action({**{k: v[:, t] for k, v in frames.items()}, OBS_GOAL: goal})[0] for t in range(6)
    ]
    states = policy.config.encode_states(torch.cat([frames[OBS_STATE], frames[OBS_ENV_STATE]], dim=-1))
    expected = policy.decoder(states, policy.config.encode_states(goal)).mean()[0]
    torch.testing.assert_close(torch.stack(acted), expected, atol=1e-5, rtol=1e-5)


@pytest.mark.parametrize("config_cls", [PlayBCConfig, GCBCConfig, LMPConfig])
def test_skip_weights_round_trip_and_train(play_dataset, tmp_path, config_cls):
    policy = _policy(play_dataset, config_cls(**(PLAY_BC if config_cls is PlayBCConfig else GOAL)))
    skip = next(m for m in policy.modules() if isinstance(m, InputSkip))
    policy.train()
    pre, _ = make_pre_post_processors(policy.config, dataset_stats=play_dataset.meta.stats)
    batch = next(iter(torch.utils.data.DataLoader(play_dataset, batch_size=4, shuffle=False)))
    loss, _ = policy.forward(pre(batch))
    loss.backward()
    assert skip.mlp[0].weight.grad is not None and skip.mlp[0].weight.grad.abs().sum() > 0
    policy.save_pretrained(tmp_path)
    loaded = type(policy).from_pretrained(tmp_path)
    assert loaded.config.input_skip_size == 24
    loaded_skip = next(m for m in loaded.modules() if isinstance(m, InputSkip))
    assert torch.equal(loaded_skip.mlp[0].weight, skip.mlp[0].weight)


@pytest.mark.parametrize("config_cls", [PlayBCConfig, GCBCConfig])
def test_off_by_default_keeps_the_old_head_width(play_dataset, config_cls):
    small = {"num_mixture_components": 3, "device": "cpu"}
    size = {"decoder_hidden_size": 16} if config_cls is PlayBCConfig else {"decoder_hidden_size": 16}
    policy = _policy(play_dataset, config_cls(**small, **size))
    assert not any(isinstance(m, InputSkip) for m in policy.modules())
    head = next(m for name, m in policy.named_modules() if name.endswith("head"))
    assert head.proj.in_features == 16
    assert not any("skip" in key for key in policy.state_dict())


@pytest.mark.parametrize("bad", [-1, 2.5])
def test_a_bad_size_names_the_field(bad):
    with pytest.raises(ValueError, match=r"PlayBCConfig.input_skip_size must be an integer >= 0"):
        PlayBCConfig(input_skip_size=bad)
    with pytest.raises(ValueError, match=r"GCBCConfig.input_skip_size must be an integer >= 0"):
        GCBCConfig(input_skip_size=bad)
