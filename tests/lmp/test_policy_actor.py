"""``rollout.actors.PolicyActor`` on goal-conditioned checkpoints: what lerobot-eval runs, on numpy."""

import numpy as np
import pytest
import torch

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.rollout.actors import PolicyActor


def _checkpoint(policy, meta, path):
    from lerobot.policies.factory import make_pre_post_processors

    pre, post = make_pre_post_processors(policy.config, dataset_stats=meta.stats)
    for part in (policy, pre, post):
        part.save_pretrained(path)
    return pre, post


def _observation(seed: int) -> dict:
    rng = np.random.default_rng(seed)
    return {
        F.ENV_KEY_STATE: rng.normal(size=8).astype(np.float32),
        F.ENV_KEY_ENV_STATE: rng.normal(size=11).astype(np.float32),
        F.ENV_KEY_GOAL: rng.normal(size=19).astype(np.float32),
    }


@pytest.mark.parametrize("policy_type", ["lmp", "gcbc"])
def test_actor_matches_the_stock_step_on_an_env_observation(
    tiny_policy, goal_dataset_meta, tmp_path, policy_type
):
    policy = tiny_policy(policy_type, action_selection="mean").eval()
    pre, post = _checkpoint(policy, goal_dataset_meta, tmp_path)
    actor = PolicyActor(tmp_path, types=("lmp", "gcbc"))
    obs = [_observation(seed) for seed in range(4)]
    torch.manual_seed(1)
    actor.reset()
    ours = [actor.act_observation(o) for o in obs]
    torch.manual_seed(1)
    policy.reset()
    stock = []
    for o in obs:
        batch = {
            F.OBS_STATE: torch.as_tensor(o[F.ENV_KEY_STATE])[None],
            F.OBS_ENV_STATE: torch.as_tensor(o[F.ENV_KEY_ENV_STATE])[None],
            F.OBS_GOAL: torch.as_tensor(o[F.ENV_KEY_GOAL])[None],
        }
        with torch.no_grad():
            stock.append(post(policy.select_action(pre(batch)))[0].numpy())
    assert ours[0].shape == (8,) and ours[0].dtype == np.float32
    for a, b in zip(ours, stock, strict=True):
        np.testing.assert_array_equal(a, b)
    other = actor.act_observation(obs[0], goal=obs[1][F.ENV_KEY_GOAL])  # a given goal replaces the env's
    assert other.shape == (8,)


def test_actor_checks_type_overrides_and_resets(tiny_policy, goal_dataset_meta, tmp_path):
    _checkpoint(tiny_policy("gcbc").eval(), goal_dataset_meta, tmp_path)
    with pytest.raises(ValueError, match=r"holds a 'gcbc' policy; expected one of \['play_bc'\]"):
        PolicyActor(tmp_path, types=("play_bc",))
    with pytest.raises(ValueError, match="policy type 'gcbc' has no plan_selection"):
        PolicyActor(tmp_path, plan_selection="mean")
    with pytest.raises(ValueError, match="temperature: expected > 0"):
        PolicyActor(tmp_path, temperature=0)
    with pytest.raises(FileNotFoundError, match="no config.json"):
        PolicyActor(tmp_path / "missing")
    actor = PolicyActor(tmp_path, action_selection="mode")
    assert actor.policy.config.action_selection == "mode"
    with pytest.raises(ValueError, match="resets all envs at once"):
        actor.reset_envs(np.array([True]))
