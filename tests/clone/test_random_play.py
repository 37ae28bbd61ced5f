"""The random-exploration baseline: Gaussian actions with the human stats, clipped to the human range."""

import math
from pathlib import Path

import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.datasets.random_play import RandomPlayConfig, generate_random_play, human_action_stats
from lerobot_play.rollout.actors import RandomActor

SAMPLES = 200_000


def _clipped_normal_moments(mean, std, low, high):
    """Exact mean and std of clip(N(mean, std), low, high), per dimension."""
    out_mean, out_std = [], []
    for m, s, a, b in zip(mean, std, low, high, strict=True):
        if s == 0:
            v = min(max(m, a), b)
            out_mean.append(v)
            out_std.append(0.0)
            continue
        al, be = (a - m) / s, (b - m) / s
        cdf = lambda z: 0.5 * (1 + math.erf(z / math.sqrt(2)))  # noqa: E731
        pdf = lambda z: math.exp(-z * z / 2) / math.sqrt(2 * math.pi)  # noqa: E731
        p_in = cdf(be) - cdf(al)
        # E[X 1(a<X<b)] and E[X^2 1(a<X<b)] of the normal
        e1 = m * p_in + s * (pdf(al) - pdf(be))
        e2 = (m * m + s * s) * p_in + 2 * m * s * (pdf(al) - pdf(be)) + s * s * (al * pdf(al) - be * pdf(be))
        first = a * cdf(al) + b * (1 - cdf(be)) + e1
        second = a * a * cdf(al) + b * b * (1 - cdf(be)) + e2
        out_mean.append(first)
        out_std.append(math.sqrt(max(second - first * first, 0.0)))
    return np.array(out_mean), np.array(out_std)


def test_random_actor_matches_the_clipped_gaussian():
    mean = np.array([0.0, 0.01, -0.01, 0.0, 0.02, 0.0, 0.001, 0.0])
    std = np.array([0.01, 0.01, 0.005, 0.05, 0.05, 0.0, 0.002, 0.003])
    low, high = mean - 1.0 * std - 0.001, mean + 2.0 * std + 0.001
    actor = RandomActor(mean, std, low, high)
    actor.reset(SAMPLES, seed=0)
    a = actor.act(np.zeros((SAMPLES, F.STATE_DIM)), np.zeros((SAMPLES, F.ENV_DIM)))
    assert a.shape == (SAMPLES, F.ACTION_DIM) and a.dtype == np.float32
    assert (a >= low.astype(np.float32)).all() and (a <= high.astype(np.float32)).all()
    want_mean, want_std = _clipped_normal_moments(mean, std, low, high)
    np.testing.assert_allclose(a.mean(0), want_mean, atol=4 * std.max() / math.sqrt(SAMPLES))
    np.testing.assert_allclose(a.std(0), want_std, rtol=0.01, atol=1e-6)
    actor.reset(SAMPLES, seed=0)
    np.testing.assert_array_equal(actor.act(np.zeros((SAMPLES, 8)), np.zeros((SAMPLES, 11))), a)


def test_random_play_uses_the_reference_stats(tmp_path, human_root):
    from lerobot.datasets import LeRobotDataset

    stats = human_action_stats(human_root)
    meta_stats = LeRobotDataset("local/h", root=human_root).meta.stats[F.ACTION]
    for name in ("mean", "std", "min", "max"):
        np.testing.assert_allclose(stats[name], meta_stats[name])
    cfg = RandomPlayConfig(
        reference=str(human_root),
        output_dir=str(tmp_path / "run"),
        hours=8 * 1.0 / 3600,
        episode_seconds=1.0,
        seed=1,
        num_envs=4,
        num_workers=1,
    )
    assert cfg.initial_states == str(human_root)  # same start states as cloned play by default
    summary = generate_random_play(cfg)
    ds = LeRobotDataset("local/random", root=Path(summary["dataset"]), video_backend="pyav")
    table = ds.hf_dataset.data.table
    actions = np.asarray(table.column(F.ACTION).to_pylist())
    assert set(table.column(F.SOURCE_KEY).to_pylist()) == {"random"}
    assert np.asarray(ds.meta.episodes["length"]).tolist() == [30] * (8 - summary["dropped_episodes"])
    assert (actions >= stats["min"] - 1e-6).all() and (actions <= stats["max"] + 1e-6).all()
    want_mean, want_std = _clipped_normal_moments(stats["mean"], stats["std"], stats["min"], stats["max"])
    n = len(actions)
    np.testing.assert_allclose(actions.mean(0), want_mean, atol=float(5 * stats["std"].max() / math.sqrt(n)))
    np.testing.assert_allclose(actions.std(0), want_std, rtol=0.15, atol=1e-6)


def test_random_play_needs_a_reference(tmp_path):
    with pytest.raises(ValueError, match="reference"):
        RandomPlayConfig(output_dir=str(tmp_path))
