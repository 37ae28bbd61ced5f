"""decoder_type="mlp": the goal decoders (GCBC, LMP) read each step on its own, in training and in acting;
the recurrent decoder stays the default."""

import pytest
import torch
from lerobot.policies.factory import make_policy, make_pre_post_processors

from lerobot_play.datasets.features import OBS_ENV_STATE, OBS_GOAL, OBS_STATE
from lerobot_play.policies.common.feedforward import FeedForwardCore, make_decoder_core
from lerobot_play.policies.common.recurrent import RecurrentCore
from lerobot_play.policies.gcbc import GCBCConfig
from lerobot_play.policies.lmp import LMPConfig

GOAL = {
    "num_mixture_components": 3,
    "device": "cpu",
    "push_to_hub": False,
    "decoder_hidden_size": 16,
    "decoder_num_layers": 2,
    "window_min_length": 8,
    "decoder_type": "mlp",
}
LMP = {**GOAL, "latent_dim": 4, "posterior_hidden_size": 8, "prior_hidden_size": 8, "prior_num_layers": 1}


def _policy(play_dataset, config):
    torch.manual_seed(0)
    return make_policy(config, ds_meta=play_dataset.meta).eval()


def _frames(policy, start, length):
    table = policy.window_source.table
    rows = torch.arange(start, start + length)
    return table, {key: col[rows].unsqueeze(0) for key, col in table.columns.items()}


def test_the_core_is_per_step_and_its_state_is_empty():
    torch.manual_seed(0)
    core = FeedForwardCore(input_size=5, hidden_size=7, num_layers=3)
    x = torch.randn(2, 6, 5)
    out, state = core(x)
    assert out.shape == (2, 6, 7) and (out >= 0).all()
    assert state[0].shape == (0, 2, 0)
    shuffled = x[:, torch.randperm(6)]
    torch.testing.assert_close(core(shuffled)[0], core.mlp(shuffled))  # no mixing across time
    step_out, step_state = core.step(x[:, 3], state)
    torch.testing.assert_close(step_out, out[:, 3])
    assert step_state is state
    assert sum(isinstance(m, torch.nn.Linear) for m in core.mlp) == 3
    assert isinstance(make_decoder_core("rnn", 5, 7, 2, "gru"), RecurrentCore)
    with pytest.raises(ValueError, match=r"decoder_type must be one of \('rnn', 'mlp'\), got 'tcn'"):
        make_decoder_core("tcn", 5, 7, 2, "lstm")


@pytest.mark.parametrize("delta", [False, True])
def test_gcbc_acting_ignores_history_and_equals_the_training_pass(play_dataset, delta):
    policy = _policy(play_dataset, GCBCConfig(**GOAL, state_delta_input=delta, action_selection="mean"))
    assert isinstance(policy.decoder.core, FeedForwardCore)
    assert not any(isinstance(m, torch.nn.LSTM) for m in policy.modules())
    table, frames = _frames(policy, start=45, length=12)
    goal = torch.cat([table.columns[OBS_STATE][60], table.columns[OBS_ENV_STATE][60]]).unsqueeze(0)
    policy.reset()
    acted = [
        policy.select_action({**{k: v[:, t] for k, v in frames.items()}, OBS_GOAL: goal})[0]
        for t in range(12)
    ]
    states = policy.config.encode_states(torch.cat([frames[OBS_STATE], frames[OBS_ENV_STATE]], dim=-1))
    expected = policy.decoder(states, policy.config.encode_states(goal), previous=states[:, 0]).mean()[0]
    torch.testing.assert_close(torch.stack(acted), expected, atol=1e-5, rtol=1e-5)
    # the action at frame 50 depends on the frames before it only through the state change (delta)
    last = {**{k: v[:, 11] for k, v in frames.items()}, OBS_GOAL: goal}
    policy.reset()
    if delta:
        policy.select_action({**{k: v[:, 10] for k, v in frames.items()}, OBS_GOAL: goal})
    torch.testing.assert_close(policy.select_action(last)[0], acted[11], atol=1e-5, rtol=1e-5)


@pytest.mark.parametrize("config_cls", [GCBCConfig, LMPConfig])
def test_mlp_decoder_trains_and_round_trips(play_dataset, tmp_path, config_cls):
    policy = _policy(play_dataset, config_cls(**(LMP if config_cls is LMPConfig else GOAL)))
    core = next(m for m in policy.modules() if isinstance(m, FeedForwardCore))
    policy.train()
    pre, _ = make_pre_post_processors(policy.config, dataset_stats=play_dataset.meta.stats)
    batch = next(iter(torch.utils.data.DataLoader(play_dataset, batch_size=4, shuffle=False)))
    loss, _ = policy.forward(pre(batch))
    loss.backward()
    assert torch.isfinite(loss) and core.mlp[0].weight.grad.abs().sum() > 0
    policy.save_pretrained(tmp_path)
    loaded = type(policy).from_pretrained(tmp_path)
    assert loaded.config.decoder_type == "mlp"
    loaded_core = next(m for m in loaded.modules() if isinstance(m, FeedForwardCore))
    assert torch.equal(loaded_core.mlp[2].weight, core.mlp[2].weight)
    loaded.eval().reset()
    _, frames = _frames(policy, start=45, length=1)
    obs = {k: v[:, 0].expand(3, -1) for k, v in frames.items()}
    obs[OBS_GOAL] = torch.cat([obs[OBS_STATE], obs[OBS_ENV_STATE]], dim=-1)
    assert loaded.select_action(obs).shape == (3, 8)  # batched acting, and the replan path of LMP
    with pytest.raises(ValueError, match="batch size changed from 3 to 2"):
        loaded.select_action({k: v[:2] for k, v in obs.items()})


def test_rnn_is_the_default_and_bad_values_name_the_field():
    assert GCBCConfig().decoder_type == "rnn" and LMPConfig().decoder_type == "rnn"
    with pytest.raises(
        ValueError, match=r"GCBCConfig.decoder_type must be one of \('rnn', 'mlp'\), got 'cnn'"
    ):
        GCBCConfig(decoder_type="cnn")
    with pytest.raises(ValueError, match=r"LMPConfig.input_skip_size=32 with decoder_type='mlp': expected 0"):
        LMPConfig(decoder_type="mlp", input_skip_size=32)
