"""state_delta_input: the state change s_t - s_{t-1} as an input, the same in training and in acting."""

import pytest
import torch
from lerobot.policies.factory import make_policy

from lerobot_play.datasets.features import ACTION, OBS_ENV_STATE, OBS_GOAL, OBS_STATE, STATE_DIM
from lerobot_play.policies.common.state_delta import PreviousState, StateDelta
from lerobot_play.policies.gcbc import GCBCConfig
from lerobot_play.policies.lmp import LMPConfig
from lerobot_play.policies.play_bc import PlayBCConfig

SMALL = {"num_mixture_components": 3, "device": "cpu", "push_to_hub": False, "state_delta_input": True}
GOAL_SMALL = {**SMALL, "decoder_hidden_size": 32, "decoder_num_layers": 1, "window_min_length": 8}


def _policy(play_dataset, config):
    torch.manual_seed(0)
    return make_policy(config, ds_meta=play_dataset.meta).eval()


def _training_table(policy):
    return policy.frame_table if hasattr(policy, "frame_table") else policy.window_source.table


def _episode_frames(table, start, length):
    """Normalized (1, T, D) values of frames ``start .. start + length - 1`` of the table."""
    rows = torch.arange(start, start + length)
    return {key: col[rows].unsqueeze(0) for key, col in table.columns.items()}


def test_previous_rows_stay_inside_the_episode(play_dataset):
    policy = _policy(play_dataset, PlayBCConfig(decoder_hidden_size=16, **SMALL))
    table = policy.frame_table  # episodes of 5, 40, 70, 90 frames: they start at rows 0, 5, 45, 115
    rows = torch.tensor([0, 1, 4, 5, 6, 45, 114, 115, 204])
    assert table.previous_rows(rows).tolist() == [0, 0, 3, 5, 5, 45, 113, 115, 203]
    win = table.windows(torch.tensor([5, 6]), 4, 4)
    assert torch.equal(win.previous[OBS_STATE][0], win.values[OBS_STATE][0, 0])  # episode start: itself
    assert torch.equal(win.previous[OBS_STATE][1], table.columns[OBS_STATE][5])


@pytest.mark.parametrize("config_cls", [PlayBCConfig, GCBCConfig, LMPConfig])
def test_scale_is_fitted_on_the_training_set_and_saved(play_dataset, tmp_path, config_cls):
    extra = {"decoder_hidden_size": 16} if config_cls is PlayBCConfig else GOAL_SMALL
    policy = _policy(play_dataset, config_cls(**{**SMALL, **extra}))
    delta = next(m for m in policy.modules() if isinstance(m, StateDelta))
    encode = getattr(policy.config, "encode_states", None)  # the goal policies' state encoding
    differences = _training_table(policy).within_episode_differences(policy.config.state_keys, encode)
    spread = (differences * delta.scale).std(dim=0)
    moving = differences.std(dim=0) > 1e-3  # the frame-index column moves by a constant step
    torch.testing.assert_close(spread[moving], torch.ones(int(moving.sum())), atol=1e-4, rtol=1e-4)
    policy.save_pretrained(tmp_path)
    loaded = type(policy).from_pretrained(tmp_path)
    loaded_delta = next(m for m in loaded.modules() if isinstance(m, StateDelta))
    assert torch.equal(loaded_delta.scale, delta.scale)
    assert not torch.equal(loaded_delta.scale, torch.ones_like(delta.scale))


def test_play_bc_acting_step_by_step_equals_the_training_pass(play_dataset):
    """From an episode start the acting deltas (zero first, then s_t - s_{t-1}) are the training ones."""
    policy = _policy(play_dataset, PlayBCConfig(decoder_hidden_size=16, action_selection="mean", **SMALL))
    frames = _episode_frames(policy.frame_table, start=45, length=12)  # episode 2 from its first frame
    x = policy._state_input(frames, window=True)  # (1, T, 19)
    expected = policy.model(x, previous=x[:, 0]).mean()[0]  # (T, A)
    policy.reset()
    acted = [policy.select_action({k: v[:, t] for k, v in frames.items()})[0] for t in range(12)]
    torch.testing.assert_close(torch.stack(acted), expected, atol=1e-5, rtol=1e-5)
    # without the delta the actions differ: the input is really used
    policy.reset()
    policy.model.delta.scale.zero_()
    assert not torch.allclose(policy.select_action({k: v[:, 1] for k, v in frames.items()})[0], acted[1])


def test_gcbc_restart_keeps_the_previous_state_like_a_mid_episode_window(play_dataset):
    """GCBC restarts its decoder every ``replan_every`` calls; the restarted steps must match a training
    window that starts there, whose first delta is taken from the frame before it."""
    config = GCBCConfig(**GOAL_SMALL, replan_every=4, action_selection="mean")
    policy = _policy(play_dataset, config)
    table = policy.window_source.table
    frames = _episode_frames(table, start=45, length=8)
    goal_raw = torch.cat([table.columns[OBS_STATE][60], table.columns[OBS_ENV_STATE][60]])  # as preprocessed
    acted = []
    policy.reset()
    for t in range(8):
        batch = {k: v[:, t] for k, v in frames.items()}
        acted.append(policy.select_action({**batch, OBS_GOAL: goal_raw.unsqueeze(0)})[0])
    states = config.encode_states(torch.cat([frames[OBS_STATE], frames[OBS_ENV_STATE]], dim=-1))  # (1, 8, 26)
    goal = config.encode_states(goal_raw.unsqueeze(0))
    second = policy.decoder(states[:, 4:], goal, previous=states[:, 3]).mean()[0]  # window at frame 49
    torch.testing.assert_close(torch.stack(acted[4:]), second, atol=1e-5, rtol=1e-5)
    first = policy.decoder(states[:, :4], goal, previous=states[:, 0]).mean()[0]
    torch.testing.assert_close(torch.stack(acted[:4]), first, atol=1e-5, rtol=1e-5)


def test_reset_envs_restarts_the_delta_of_finished_envs_only():
    delta = StateDelta(STATE_DIM, clip=10.0)
    previous = PreviousState()
    a, b = torch.zeros(3, STATE_DIM), torch.ones(3, STATE_DIM)
    assert torch.equal(previous.delta(delta, a), torch.zeros(3, STATE_DIM))  # first step: zero
    previous.reset_envs(torch.tensor([True, False, False]))
    out = previous.delta(delta, b)
    assert torch.equal(out[0], torch.zeros(STATE_DIM))
    assert torch.equal(out[1:], torch.ones(2, STATE_DIM))
    assert torch.equal(previous.delta(delta, 2 * b), torch.ones(3, STATE_DIM))  # all envs carry on
    with pytest.raises(ValueError, match="number of envs changed"):
        previous.delta(delta, torch.zeros(2, STATE_DIM))
    previous.reset()
    assert torch.equal(previous.delta(delta, torch.zeros(2, STATE_DIM)), torch.zeros(2, STATE_DIM))


def test_delta_is_clipped_and_fit_checks_its_input():
    delta = StateDelta(STATE_DIM, clip=3.0)
    out = delta.step(torch.full((1, STATE_DIM), 100.0), torch.zeros(1, STATE_DIM))
    assert torch.equal(out, torch.full((1, STATE_DIM), 3.0))
    with pytest.raises(ValueError, match=r"expected \(N, 8\)"):
        delta.fit(torch.zeros(10, 5))


def test_off_by_default_and_old_checkpoints_keep_their_shapes(play_dataset):
    """The paper's default reads s_t only: no StateDelta module, the input widths of before."""
    policy = _policy(
        play_dataset, PlayBCConfig(decoder_hidden_size=16, num_mixture_components=3, device="cpu")
    )
    assert policy.model.delta is None
    assert policy.model.core.rnn.input_size == 19
    assert policy.model.head.proj.in_features == 16
    assert ACTION in policy.config.output_features


def test_a_missing_or_unexpected_state_change_is_refused(play_dataset):
    policy = _policy(play_dataset, PlayBCConfig(decoder_hidden_size=16, **SMALL))
    x = torch.zeros(2, 19)
    state = policy.model.core.initial_state(2, x.device, x.dtype)
    with pytest.raises(ValueError, match="state_delta_input=True but given no state change"):
        policy.model.step(x, state)
    plain = _policy(
        play_dataset, PlayBCConfig(decoder_hidden_size=16, num_mixture_components=3, device="cpu")
    )
    with pytest.raises(ValueError, match="state_delta_input=False but given a state change"):
        plain.model.step(x, state, torch.zeros(2, 19))
