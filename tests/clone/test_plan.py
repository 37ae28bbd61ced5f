"""The episode plan (shards, waves, seeds), on hand-built data."""

import pytest

from lerobot_play.rollout.plan import EPISODE_SEED_STRIDE, RolloutPlan, shards_of_rank


def test_plan_deals_every_episode_once_in_waves():
    plan = RolloutPlan.from_duration(hours=0.1, episode_seconds=60, seed=3, num_shards=2, envs_per_shard=2)
    assert plan.num_episodes == 6 and plan.episode_steps == 1800
    assert plan.waves(0) == [[0, 2], [4]] and plan.waves(1) == [[1, 3], [5]]
    every = sorted(e for s in range(2) for e in plan.shard_episodes(s))
    assert every == list(range(6))
    assert plan.episode_seed(4) == 3 * EPISODE_SEED_STRIDE + 4
    assert plan.episode_of_seed(plan.episode_seed(4)) == 4
    assert plan.episode_of_seed(4 * EPISODE_SEED_STRIDE + 4) is None  # another run's seed
    assert plan.wave_seed(0, 1) != plan.wave_seed(1, 1) != plan.wave_seed(0, 0)


def test_plan_rounds_up_to_whole_episodes_and_rejects_bad_values():
    plan = RolloutPlan.from_duration(
        hours=1.5 / 3600, episode_seconds=1, seed=0, num_shards=1, envs_per_shard=4
    )
    assert (plan.num_episodes, plan.episode_steps) == (2, 30)
    with pytest.raises(ValueError, match="hours"):
        RolloutPlan.from_duration(0, 60, 0, 1, 1)
    with pytest.raises(ValueError, match="episode_seconds"):
        RolloutPlan.from_duration(1, 0.001, 0, 1, 1)
    with pytest.raises(ValueError, match="seed"):
        RolloutPlan(1, 1, 1, 1, seed=-1)
    assert shards_of_rank(1, world_size=3, workers_per_rank=2) == [2, 3]
    with pytest.raises(ValueError, match="rank"):
        shards_of_rank(3, world_size=3, workers_per_rank=2)
