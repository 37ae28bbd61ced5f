"""PlayBCPolicy: learning, the loss mask, the recurrent state across calls, save/load."""

import pytest
import torch
from lerobot.datasets import EpisodeAwareSampler
from lerobot.policies.factory import make_policy, make_pre_post_processors

from lerobot_play.datasets.features import ACTION, OBS_ENV_STATE, OBS_STATE
from lerobot_play.policies.common.recurrent import RecurrentCore
from lerobot_play.policies.common.windows import PAD_MASK_KEY
from lerobot_play.policies.play_bc import PlayBCConfig
from lerobot_play.policies.play_bc.modeling_play_bc import PlayBCPolicy

OBS_KEYS = (OBS_STATE, OBS_ENV_STATE)


def small_config(**overrides) -> PlayBCConfig:
    fields = {
        "decoder_hidden_size": 64,
        "decoder_num_layers": 1,
        "num_mixture_components": 3,
        "device": "cpu",
    }
    return PlayBCConfig(push_to_hub=False, **{**fields, **overrides})


def build(play_dataset, **overrides):
    """Policy and processors exactly as lerobot-train builds them (make_policy with the dataset meta)."""
    torch.manual_seed(0)
    cfg = small_config(**overrides)
    policy = make_policy(cfg, ds_meta=play_dataset.meta)
    pre, post = make_pre_post_processors(cfg, dataset_stats=play_dataset.meta.stats)
    return policy, pre, post


def frame_batches(play_dataset, batch_size=16, seed=0):
    sampler = EpisodeAwareSampler(
        play_dataset.meta.episodes["dataset_from_index"],
        play_dataset.meta.episodes["dataset_to_index"],
        shuffle=True,
        seed=seed,
    )
    loader = torch.utils.data.DataLoader(play_dataset, batch_size=batch_size, sampler=sampler, drop_last=True)
    while True:
        yield from loader


@pytest.mark.parametrize("rnn_type", ["lstm", "gru"])
def test_single_steps_equal_the_window_pass(rnn_type):
    torch.manual_seed(0)
    core = RecurrentCore(input_size=19, hidden_size=32, num_layers=2, rnn_type=rnn_type)
    x = torch.randn(3, 20, 19)
    window_out, final = core(x)
    state = core.initial_state(3, x.device, x.dtype)
    steps = []
    for t in range(x.shape[1]):
        out, state = core.step(x[:, t], state)
        steps.append(out)
    torch.testing.assert_close(torch.stack(steps, 1), window_out, atol=1e-5, rtol=1e-5)
    for a, b in zip(state, final, strict=True):
        torch.testing.assert_close(a, b, atol=1e-5, rtol=1e-5)


def test_small_model_overfits_a_tiny_dataset(play_dataset):
    """16 windows of 16 steps, cut from the RAM table by frame index, learned far below the initial loss."""
    policy, pre, _ = build(play_dataset, window_min_length=16, window_max_length=16)
    optimizer = torch.optim.Adam(policy.parameters(), lr=1e-2)
    batch = pre(next(frame_batches(play_dataset)))
    losses = []
    for _ in range(300):
        loss, info = policy(batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        losses.append(loss.item())
        assert 1 <= info["window_len"] <= 16
    start, end = sum(losses[:5]) / 5, sum(losses[-5:]) / 5
    assert start > 40.0  # ~8 * ln(256) = 44 nats per step at initialisation
    assert end < 0.45 * start, f"loss {start:.1f} -> {end:.1f}"


def test_loss_ignores_padded_steps(play_dataset):
    policy, _, _ = build(play_dataset)
    g = torch.Generator().manual_seed(0)
    batch = {
        OBS_STATE: torch.randn(4, 10, 8, generator=g),
        OBS_ENV_STATE: torch.randn(4, 10, 11, generator=g),
        ACTION: torch.rand(4, 10, 8, generator=g) * 2 - 1,
        PAD_MASK_KEY: torch.arange(10)[None] >= torch.tensor([10, 7, 3, 1])[:, None],
    }
    loss, _ = policy(batch)
    per_window, _ = policy(batch, reduction="none")
    changed = {k: v.clone() for k, v in batch.items()}
    pad = batch[PAD_MASK_KEY]
    for key in OBS_KEYS + (ACTION,):
        changed[key][pad] = torch.randn_like(changed[key][pad]) * 100
    loss2, _ = policy(changed)
    assert loss2.item() == loss.item()
    assert torch.equal(policy(changed, reduction="none")[0], per_window)
    unpadded = {**batch, PAD_MASK_KEY: torch.zeros_like(pad)}
    assert policy(unpadded)[0].item() != loss.item()  # the mask does matter


def test_table_batch_equals_the_same_windows_given_directly(play_dataset):
    """The RAM path feeds the network the same normalized windows as a pre-windowed batch."""
    policy, pre, _ = build(play_dataset)
    frames = pre(next(frame_batches(play_dataset, batch_size=8)))
    torch.manual_seed(5)
    loss_from_index, _ = policy(frames)
    torch.manual_seed(5)
    win = policy.frame_table.windows(
        frames["index"], policy.config.window_min_length, policy.config.window_max_length
    )
    direct = {**win.values, PAD_MASK_KEY: win.is_pad}
    assert policy(direct)[0].item() == pytest.approx(loss_from_index.item(), rel=1e-6)


def _rollout(policy, pre, post, obs_seq, seed):
    torch.manual_seed(seed)
    return torch.stack([post(policy.select_action(pre(dict(obs)))) for obs in obs_seq])


def _obs_seq(play_dataset, batch_size=3, steps=6):
    rows = [play_dataset[i] for i in range(steps * batch_size)]
    return [
        {k: torch.stack([rows[t * batch_size + b][k] for b in range(batch_size)]) for k in OBS_KEYS}
        for t in range(steps)
    ]


def test_reset_clears_the_recurrent_state(play_dataset):
    policy, pre, post = build(play_dataset)
    policy.eval()
    obs = _obs_seq(play_dataset)
    policy.reset()
    first = _rollout(policy, pre, post, obs, seed=1)
    assert policy._rnn_state is not None and policy._rnn_state[0].abs().sum() > 0
    carried = _rollout(policy, pre, post, obs, seed=1)  # same seed, state carried over
    policy.reset()
    assert policy._rnn_state is None
    again = _rollout(policy, pre, post, obs, seed=1)
    assert first.shape == (6, 3, 8)
    assert torch.equal(first, again)
    assert not torch.equal(first, carried)
    # per-env reset: env 0 restarts from zero, env 1 and 2 keep their state
    state_before = [s.clone() for s in policy._rnn_state]
    policy.reset_envs(torch.tensor([True, False, False]))
    assert policy._rnn_state[0][:, 0].abs().sum() == 0
    torch.testing.assert_close(policy._rnn_state[0][:, 1:], state_before[0][:, 1:])


def test_deterministic_modes_repeat_without_seeding(play_dataset):
    for mode in ("mode", "mean"):
        policy, pre, post = build(play_dataset, action_selection=mode)
        obs = _obs_seq(play_dataset)
        policy.reset()
        a = torch.stack([policy.select_action(pre(dict(o))) for o in obs])
        policy.reset()
        b = torch.stack([policy.select_action(pre(dict(o))) for o in obs])
        assert torch.equal(a, b)
        assert a.abs().max() <= 1.0


def test_save_load_round_trip_gives_identical_actions(play_dataset, tmp_path):
    policy, pre, post = build(play_dataset, rnn_type="gru", decoder_num_layers=2)
    optimizer = torch.optim.Adam(policy.parameters(), lr=1e-3)
    batches = frame_batches(play_dataset)
    for _ in range(3):  # move away from the initialisation
        loss, _ = policy(pre(next(batches)))
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    policy.save_pretrained(tmp_path)
    pre.save_pretrained(tmp_path)
    post.save_pretrained(tmp_path)
    assert not any("table" in k for k in policy.state_dict())

    loaded = PlayBCPolicy.from_pretrained(tmp_path)  # no dataset_meta: the inference path
    assert loaded.frame_table is None and loaded.config.rnn_type == "gru"
    pre2, post2 = make_pre_post_processors(loaded.config, pretrained_path=str(tmp_path))
    obs = _obs_seq(play_dataset)
    policy.eval()
    policy.reset()
    loaded.reset()
    torch.testing.assert_close(_rollout(loaded, pre2, post2, obs, 7), _rollout(policy, pre, post, obs, 7))


def test_actor_unrolls_a_checkpoint_in_many_envs(play_dataset, tmp_path):
    """The Python API for cloned play: numpy (N, D) in, real-unit (N, 8) actions out, per-env resets."""
    from lerobot_play.rollout.actors import PolicyActor

    policy, pre, post = build(play_dataset)
    for part in (policy, pre, post):
        part.save_pretrained(tmp_path)
    actor = PolicyActor(tmp_path, action_selection="mode")
    stats = play_dataset.meta.stats["action"]
    obs = _obs_seq(play_dataset, batch_size=5, steps=4)
    first = [actor.act(o[OBS_STATE].numpy(), o[OBS_ENV_STATE].numpy()) for o in obs]
    assert first[0].shape == (5, 8) and first[0].dtype == "float32"
    low, high = (torch.as_tensor(stats[k]).numpy() for k in ("min", "max"))
    assert all(((a >= low - 1e-6) & (a <= high + 1e-6)).all() for a in first)
    actor.reset()
    again = [actor.act(o[OBS_STATE].numpy(), o[OBS_ENV_STATE].numpy()) for o in obs]
    assert all((a == b).all() for a, b in zip(first, again, strict=True))
    actor.reset_envs(done=[True, False, False, False, False])
    assert (
        actor.policy._rnn_state[0][:, 0].abs().sum() == 0 and actor.policy._rnn_state[0][:, 1].abs().sum() > 0
    )
    with pytest.raises(ValueError, match="'observation.state' must be a \\(N, D\\) batch"):
        actor.act(obs[0][OBS_STATE][0].numpy(), obs[0][OBS_ENV_STATE].numpy())


def test_actor_drives_real_playroom_envs(play_dataset, tmp_path):
    import gymnasium as gym

    import lerobot_play.envs  # noqa: F401  (registers the gym id)
    from lerobot_play.rollout.actors import PolicyActor

    env_id = "lerobot_play/Playroom-v0"
    assert env_id in gym.registry
    policy, pre, post = build(play_dataset)
    for part in (policy, pre, post):
        part.save_pretrained(tmp_path)
    actor = PolicyActor(tmp_path)  # sampling, as for cloned play
    envs = gym.vector.SyncVectorEnv([lambda: gym.make(env_id, render_mode=None) for _ in range(2)])
    obs, _ = envs.reset(seed=0)
    actor.reset()
    start = obs["environment_state"].copy()
    for _ in range(5):
        obs, _, terminated, truncated, _ = envs.step(actor.act(obs["agent_pos"], obs["environment_state"]))
        actor.reset_envs(terminated | truncated)
    assert obs["agent_pos"].shape == (2, 8) and start.shape == (2, 11)
    envs.close()
