"""The episode plan (shards, waves, seeds) and the coverage counts, on hand-built data."""

import numpy as np
import pytest

from lerobot_play.coverage import (
    FRAMES_PER_HOUR,
    NUM_BINS,
    Quantizer,
    count_cells,
    coverage_curve,
    cumulative_counts,
)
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


def test_quantizer_bins_below_inner_above():
    q = Quantizer.from_reference(np.array([[0.0, 5.0], [8.0, 5.0]]))
    x = np.array([[-0.1, 5.0], [0.0, 5.0], [0.99, 4.0], [1.0, 6.0], [7.99, 5.0], [8.0, 5.0], [8.01, 5.0]])
    assert q.bins(x).tolist() == [[0, 1], [1, 1], [1, 0], [2, 9], [8, 1], [8, 1], [9, 1]]
    assert q.cells(x).tolist() == [1, 11, 10, 29, 81, 81, 91]  # base-10 digits of the bins
    assert NUM_BINS == 10
    with pytest.raises(ValueError, match="dims"):
        q.bins(np.zeros((2, 3)))


def test_cumulative_coverage_counts_new_cells_per_source():
    human = np.array(
        [[0.0], [1.0], [2.0], [3.0], [4.0], [5.0], [6.0], [7.0], [8.0]] * 2
    )  # 8 inner cells, twice
    repeat = np.array([[0.5], [7.5]] * 9)  # nothing new
    novel = np.array([[-1.0], [9.0], [-2.0], [4.2]])  # below, above, below again, inner (old)
    curves = coverage_curve(human, {"repeat": repeat, "novel": novel}, points=4)
    assert [c.source for c in curves] == ["human", "repeat", "novel"]
    assert curves[0].cells[-1] == 8 and curves[0].new_cells == 8
    assert curves[1].new_cells == 0 and curves[1].cells[-1] == 8
    assert curves[2].new_cells == 2 and curves[2].cells[-1] == 10
    assert curves[2].new_cells_per_hour == pytest.approx(2 / (4 / FRAMES_PER_HOUR))
    assert curves[2].hours[0] == pytest.approx(len(human) / FRAMES_PER_HOUR)  # stacked on top of human


def test_cumulative_counts_is_count_of_prefixes():
    rng = np.random.default_rng(0)
    cells = rng.integers(0, 30, size=200)
    at = np.array([0, 1, 17, 100, 200])
    assert cumulative_counts(cells, at).tolist() == [count_cells(cells[:k]) if k else 0 for k in at]
