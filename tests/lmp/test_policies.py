"""LMP and GCBC as LeRobot policies: shapes, re-planning, reset, overfitting, save/load, bad input."""

import pytest
import torch

from lerobot_play.datasets.features import OBS_ENV_STATE, OBS_GOAL, OBS_STATE

POLICY_TYPES = ["lmp", "gcbc"]


def _obs(batch=3, seed=0):
    g = torch.Generator().manual_seed(seed)
    return {
        OBS_STATE: torch.randn(batch, 8, generator=g),
        OBS_ENV_STATE: torch.randn(batch, 11, generator=g),
        OBS_GOAL: torch.randn(batch, 19, generator=g),
        "task": ["open_drawer"] * batch,  # lerobot-eval adds keys the policy must ignore
        "action": None,
    }


def test_prior_and_posterior_shapes(tiny_policy):
    policy = tiny_policy("lmp", latent_dim=5)
    width = policy.config.input_state_dim  # the encoded state (26)
    states, actions = torch.randn(4, 9, width), torch.randn(4, 9, 8)
    posterior = policy.model.recognition(states, actions, torch.tensor([9, 2, 5, 1]))
    prior = policy.model.proposal(states[:, 0], torch.randn(4, width))
    for dist in (posterior, prior):
        assert dist.mean.shape == dist.std.shape == (4, 5)
        assert (dist.std > 0).all()
    decoded = policy.model.decoder(states, torch.randn(4, width), posterior.rsample())
    assert decoded.means.shape == (4, 9, 8, 3)


def test_lmp_replans_exactly_every_n_calls_and_reset_starts_a_new_plan(tiny_policy):
    policy = tiny_policy("lmp", replan_every=4).eval()
    torch.manual_seed(0)
    obs, plans = _obs(), []
    for _ in range(12):
        action = policy.select_action(obs)
        assert action.shape == (3, 8) and action.abs().max() <= 1.0
        plans.append(policy._plan.clone())
    changed = [t for t in range(1, 12) if not torch.equal(plans[t], plans[t - 1])]
    assert changed == [4, 8]
    policy.reset()
    assert policy._plan is None and policy._rnn_state is None
    policy.select_action(obs)
    assert not torch.equal(policy._plan, plans[-1])


def test_lmp_plan_mean_is_deterministic_and_depends_on_the_goal(tiny_policy):
    policy = tiny_policy("lmp", plan_selection="mean", action_selection="mode").eval()
    a1 = policy.select_action(_obs())
    policy.reset()
    a2 = policy.select_action(_obs())
    torch.testing.assert_close(a1, a2)
    policy.reset()
    other_goal = {**_obs(), OBS_GOAL: _obs(seed=5)[OBS_GOAL]}
    policy.select_action(other_goal)
    plan_other = policy._plan.clone()
    policy.reset()
    policy.select_action(_obs())
    assert not torch.equal(policy._plan, plan_other)


def test_gcbc_restarts_its_decoder_state_every_n_calls(tiny_policy):
    policy = tiny_policy("gcbc", replan_every=3, action_selection="mode").eval()
    obs = _obs()
    first = [policy.select_action(obs) for _ in range(3)]
    again = [policy.select_action(obs) for _ in range(3)]  # a restart at call 3: the same sequence
    for a, b in zip(first, again, strict=True):
        torch.testing.assert_close(a, b)
    assert not torch.equal(first[0], first[1])  # the recurrent state matters within a segment


@pytest.mark.parametrize("policy_type", POLICY_TYPES)
def test_the_goal_encoding_cache_changes_no_action(tiny_policy, policy_type):
    """Actions with the goal encoded once per goal equal those with it encoded at every call, over a goal
    that changes for one env mid-rollout (a chain's next subgoal) and a reset."""
    policy = tiny_policy(policy_type, replan_every=5).eval()
    goals = _obs(seed=1)[OBS_GOAL]
    moved = goals.clone()
    moved[1] += 0.5

    def rollout(clear_every_call: bool) -> list[torch.Tensor]:
        torch.manual_seed(0)
        policy.reset()
        actions = []
        for t in range(12):
            if t == 9:
                policy.reset()
            if clear_every_call:
                policy._goal_input.clear()
            obs = {**_obs(seed=10 + t), OBS_GOAL: (moved if 4 <= t < 9 else goals).clone()}
            actions.append(policy.select_action(obs))
        return actions

    for cached, fresh in zip(rollout(False), rollout(True), strict=True):
        assert torch.equal(cached, fresh)
    policy.reset()
    policy.select_action(_obs())
    with pytest.raises(KeyError, match="observation.goal"):  # a batch without a goal still fails clearly
        policy.select_action({k: v for k, v in _obs().items() if k != OBS_GOAL})


@pytest.mark.parametrize("policy_type", POLICY_TYPES)
def test_tiny_policy_overfits_a_tiny_dataset(tiny_policy, goal_dataset_meta, policy_type):
    from lerobot.datasets import LeRobotDataset
    from lerobot.policies.factory import make_pre_post_processors

    torch.manual_seed(0)
    # raw encoding: the synthetic dataset's state[0] is a frame counter (0..160), not a position in metres
    policy = tiny_policy(
        policy_type, decoder_hidden_size=64, window_min_length=12, window_max_length=12, state_encoding="raw"
    )
    pre, _ = make_pre_post_processors(policy.config, dataset_stats=goal_dataset_meta.stats)
    dataset = LeRobotDataset("local/lmp_test", root=goal_dataset_meta.root, episodes=[1])
    frames = [dataset[i] for i in (0, 10, 20, 30)]
    batch = pre(
        {k: torch.stack([f[k] for f in frames]) for k in ("index", OBS_STATE, OBS_ENV_STATE, "action")}
    )
    optimizer = torch.optim.Adam(policy.parameters(), lr=3e-3)
    losses = []
    for _ in range(150):
        torch.manual_seed(1)  # the same windows every step
        loss, info = policy.forward(batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        losses.append(info["nll"])
    assert losses[-1] < 0.5 * losses[0], losses[::25]


@pytest.mark.parametrize("policy_type", POLICY_TYPES)
def test_save_load_round_trip_gives_identical_actions(tiny_policy, goal_dataset_meta, tmp_path, policy_type):
    from lerobot.policies.factory import get_policy_class, make_pre_post_processors

    policy = tiny_policy(policy_type).eval()
    pre, post = make_pre_post_processors(policy.config, dataset_stats=goal_dataset_meta.stats)
    policy.save_pretrained(tmp_path)
    pre.save_pretrained(tmp_path)
    post.save_pretrained(tmp_path)
    reloaded = get_policy_class(policy_type).from_pretrained(tmp_path)
    pre2, post2 = make_pre_post_processors(reloaded.config, pretrained_path=str(tmp_path))
    assert reloaded.config.type == policy_type
    runs = []
    for p, pp, q in ((policy, pre, post), (reloaded, pre2, post2)):
        torch.manual_seed(3)
        p.reset()
        runs.append([q(p.select_action(pp(_obs()))) for _ in range(5)])
    for a, b in zip(*runs, strict=True):
        torch.testing.assert_close(a, b, rtol=0, atol=0)
    assert not torch.equal(runs[0][0], runs[0][1])


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("goal_space", "arm", "goal_space must be one of"),
        ("window_max_length", 4, r"window_max_length must be >= window_min_length \(8\), got 4"),
        ("replan_every", 0, "replan_every must be >= 1, got 0"),
        ("temperature", 0.0, "temperature must be > 0"),
        ("kl_beta", -1.0, "LMPConfig.kl_beta must be >= 0, got -1.0"),
        ("plan_selection", "mode", "plan_selection must be one of"),
    ],
)
def test_bad_config_values_name_the_field(field, value, match):
    from lerobot.policies.factory import make_policy_config

    from lerobot_play.policies.common.goal_config import GoalConditionedConfig

    policy_type = "lmp" if field in ("kl_beta", "plan_selection") else "gcbc"
    with pytest.raises(ValueError, match=match):
        make_policy_config(policy_type, window_min_length=8, **{field: value})
    assert issubclass(type(make_policy_config(policy_type)), GoalConditionedConfig)


@pytest.mark.parametrize("policy_type", POLICY_TYPES)
def test_bad_inputs_at_eval_and_training(tiny_policy, policy_type):
    policy = tiny_policy(policy_type).eval()
    with pytest.raises(KeyError, match="observation.goal"):
        policy.select_action({k: v for k, v in _obs().items() if k != OBS_GOAL})
    with pytest.raises(
        ValueError, match=r"'observation.goal' has shape \(3, 11\); expected \(3, 19\)|\(B, 19\)"
    ):
        policy.select_action({**_obs(), OBS_GOAL: torch.zeros(3, 11)})
    with pytest.raises(ValueError, match="observation.environment_state"):
        policy.select_action({**_obs(), OBS_ENV_STATE: torch.zeros(3, 7)})
    policy.select_action(_obs(batch=3))
    with pytest.raises(ValueError, match="batch size changed from 3 to 2"):
        policy.select_action(_obs(batch=2))
    with pytest.raises(ValueError, match="reduction"):
        policy.forward(
            {
                OBS_STATE: torch.zeros(1, 4, 8),
                OBS_ENV_STATE: torch.zeros(1, 4, 11),
                "action": torch.zeros(1, 4, 8),
            },
            reduction="sum",
        )


def test_policy_refuses_a_dataset_without_the_environment_state(goal_dataset_meta):
    from lerobot.configs import FeatureType, PolicyFeature
    from lerobot.policies.factory import get_policy_class, make_policy_config

    cfg = make_policy_config(
        "lmp",
        input_features={OBS_STATE: PolicyFeature(FeatureType.STATE, (8,))},
        output_features={"action": PolicyFeature(FeatureType.ACTION, (8,))},
        device="cpu",
    )
    with pytest.raises(ValueError, match="needs input feature 'observation.environment_state'"):
        get_policy_class("lmp")(cfg, dataset_meta=goal_dataset_meta)


def test_drop_n_last_frames_follows_the_shortest_window():
    from lerobot.policies.factory import make_policy_config

    assert make_policy_config("lmp").drop_n_last_frames == 31
    assert make_policy_config("gcbc", window_min_length=16, window_max_length=32).drop_n_last_frames == 15
    assert make_policy_config("lmp", drop_n_last_frames=0).drop_n_last_frames == 0
