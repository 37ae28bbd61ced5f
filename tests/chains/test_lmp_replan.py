"""LMP re-plans at once, and only in the envs whose goal changed (a chain moved on to its next subgoal)."""

import pytest
import torch
from lerobot.configs import FeatureType, PolicyFeature

from lerobot_play.datasets.features import (
    ACTION,
    ACTION_DIM,
    ENV_DIM,
    FULL_STATE_DIM,
    OBS_ENV_STATE,
    OBS_GOAL,
    OBS_STATE,
    STATE_DIM,
)

TINY_LMP = {
    "decoder_hidden_size": 16,
    "decoder_num_layers": 1,
    "num_mixture_components": 2,
    "latent_dim": 4,
    "posterior_hidden_size": 8,
    "prior_hidden_size": 8,
    "prior_num_layers": 1,
    "window_min_length": 4,
    "window_max_length": 8,
    "drop_n_last_frames": 0,
    "state_encoding": "raw",  # the tests' random states are not Playroom poses
    "device": "cpu",
    "push_to_hub": False,
}


@pytest.fixture
def policy():
    from lerobot_play.policies.lmp.configuration_lmp import LMPConfig
    from lerobot_play.policies.lmp.modeling_lmp import LMPPolicy

    torch.manual_seed(0)
    config = LMPConfig(
        **TINY_LMP,
        replan_every=8,
        input_features={
            OBS_STATE: PolicyFeature(type=FeatureType.STATE, shape=(STATE_DIM,)),
            OBS_ENV_STATE: PolicyFeature(type=FeatureType.ENV, shape=(ENV_DIM,)),
            OBS_GOAL: PolicyFeature(type=FeatureType.STATE, shape=(FULL_STATE_DIM,)),
        },
        output_features={ACTION: PolicyFeature(type=FeatureType.ACTION, shape=(ACTION_DIM,))},
    )
    return LMPPolicy(config).eval()


def _obs(goal: torch.Tensor) -> dict:
    g = torch.Generator().manual_seed(1)
    batch = goal.shape[0]
    return {
        OBS_STATE: torch.randn(batch, STATE_DIM, generator=g),
        OBS_ENV_STATE: torch.randn(batch, ENV_DIM, generator=g),
        OBS_GOAL: goal,
    }


def test_goal_change_replans_that_env_at_once_and_leaves_the_others(policy):
    goal = torch.randn(3, FULL_STATE_DIM, generator=torch.Generator().manual_seed(2))
    for _ in range(3):
        policy.select_action(_obs(goal))
    plan, state = policy._plan.clone(), [s.clone() for s in policy._rnn_state]
    new_goal = goal.clone()
    new_goal[1] += 0.5  # env 1 switched to its next subgoal
    policy.select_action(_obs(new_goal))
    assert not torch.equal(policy._plan[1], plan[1])
    torch.testing.assert_close(policy._plan[[0, 2]], plan[[0, 2]], rtol=0, atol=0)
    assert policy._steps_since_plan == 4  # the other envs keep their re-planning clock
    for s_old, s_new in zip(state, policy._rnn_state, strict=True):
        assert not torch.equal(s_old[:, 1], s_new[:, 1])
    replanned = policy._plan.clone()
    policy.select_action(_obs(new_goal))  # the same goal again: no re-plan
    torch.testing.assert_close(policy._plan, replanned, rtol=0, atol=0)


def test_replanned_env_acts_like_a_fresh_plan_from_zero_state(policy):
    policy.config.plan_selection = "mean"
    policy.config.action_selection = "mode"
    goal = torch.randn(2, FULL_STATE_DIM, generator=torch.Generator().manual_seed(3))
    other = goal.clone()
    other[0] -= 1.0
    for _ in range(5):
        policy.select_action(_obs(goal))
    switched = policy.select_action(_obs(other))  # env 0 re-plans with the new goal from a zero state
    policy.reset()
    fresh = policy.select_action(_obs(other))
    torch.testing.assert_close(switched[0], fresh[0])
    assert not torch.allclose(switched[1], fresh[1])  # env 1 kept its 6-step-old decoder state
