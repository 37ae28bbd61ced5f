"""The benchmarks' own code paths on tiny real data, through the package's public hooks
(``PlayBCPolicy.frame_table``, ``window_source`` of LMP and GCBC, ``PlayDatasetWriter(use_arrow_columns=)``,
``writer.sealed_save``): a library change that breaks a benchmark fails here, in seconds."""

from __future__ import annotations

import copy
import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from play_datasets import write_play_dataset

from lerobot_play.datasets import features as F
from lerobot_play.datasets.writer import PlayDatasetWriter
from lerobot_play.policies.common.goal_policy import windows_from_batch
from lerobot_play.policies.common.windows import INDEX_KEY, PAD_MASK_KEY

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"
DRAWER = 15  # the drawer's dimension of the 19-D state


def load_benchmark(name: str):
    """``benchmarks/<name>.py`` as a module (the folder is not a package)."""
    spec = importlib.util.spec_from_file_location(f"benchmark_{name}", BENCHMARKS / f"{name}.py")
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot load benchmarks/{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(autouse=True)
def _one_torch_thread():
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def _drawer_episode(rng: np.random.Generator, n: int = 60) -> list[tuple[np.ndarray, str]]:
    """(state, behaviour) frames: a rest, an open_drawer attempt that succeeds (open above 0.10 m), a
    close_drawer attempt that does not."""
    states = np.zeros((n, 19))
    states[:, 0:3] = (0.4, 0.0, 0.25)
    states[:, 8:11] = (0.45, 0.1, 0.025)
    states[10:30, DRAWER] = np.linspace(0.0, 0.14, 20)
    states[30:, DRAWER] = 0.14
    states += rng.normal(0.0, 1e-3, states.shape)
    behaviours = ["rest"] * 5 + ["open_drawer"] * 35 + ["close_drawer"] * (n - 40)
    return list(zip(states, behaviours, strict=True))


@pytest.fixture(scope="module")
def attempt_play(tmp_path_factory) -> Path:
    """Three 60-frame episodes with one successful task attempt each, written by the play writer."""
    rng = np.random.default_rng(0)
    root = tmp_path_factory.mktemp("bench") / "play"
    attempt = 0
    with PlayDatasetWriter(root, producer="benchmark_test") as writer:
        for episode in range(3):
            writer.start_episode(seed=episode)
            previous = None
            for state, behaviour in _drawer_episode(rng):
                if behaviour != previous:
                    attempt, previous = attempt + 1, behaviour
                action = rng.uniform(-0.01, 0.01, F.ACTION_DIM)
                writer.add_frame(state[:8], state[8:], action, behaviour=behaviour, attempt_index=attempt)
            writer.save_episode()
    return root


@pytest.mark.parametrize("name", ["gcbc", "lmp"])
def test_goal_benchmark_cuts_the_windows_the_policy_trains_on(attempt_play, name):
    bench = load_benchmark("goal_train_throughput")
    cfg, _, policy, pre, *_, loader = bench.build(name, attempt_play, batch_size=4, num_workers=0)
    source = policy.window_source
    assert source is not None and source.goal_rows is not None  # the attempts were found
    batch = next(iter(loader))

    torch.manual_seed(0)
    held = bench.windows_in_ram(policy, batch)
    torch.manual_seed(0)
    trained_on = source.windows(pre(batch))
    assert held[PAD_MASK_KEY].dtype == torch.bool and held[PAD_MASK_KEY].shape[0] == len(batch[INDEX_KEY])
    assert held[PAD_MASK_KEY].shape[1] <= cfg.policy.window_max_length
    given = windows_from_batch(policy.config, held)
    for field in ("states", "actions", "is_pad"):
        assert torch.equal(getattr(given, field), getattr(trained_on, field)), field

    loss, _ = policy(held)
    assert math.isfinite(loss.item())
    analytic, counted = bench.counted_flops(policy, held)
    assert analytic > 0 and counted > 0
    assert bench.one_update_s(copy.deepcopy(policy), held, None, reps=1) > 0


def test_play_bc_benchmark_cuts_the_windows_the_policy_trains_on(tmp_path):
    bench = load_benchmark("train_throughput")
    root = write_play_dataset(tmp_path / "ds", repo_id="local/bench_play")
    cfg, _, policy, pre, *_, loader = bench.build(root, 0, 4)
    assert (cfg.policy.decoder_num_layers, cfg.policy.decoder_hidden_size) == (2, 256)  # the CPU config
    batch = next(iter(loader))
    torch.manual_seed(0)
    held = bench.windows_in_ram(policy.frame_table, cfg.policy, batch)
    torch.manual_seed(0)
    from_frames, _ = policy(pre(batch))
    assert policy(held)[0].item() == pytest.approx(from_frames.item(), rel=1e-6)


def test_record_benchmark_runs_the_writer_paths(tmp_path, monkeypatch):
    bench = load_benchmark("record")
    monkeypatch.setattr(bench, "SYNTHETIC_FRAMES", 20)
    paths = bench.bench_writer_paths(tmp_path / "writer", episodes=1)
    assert set(paths) == {
        "stock_save_episode_s",
        "save_episode_no_embed_s",
        "save_episode_no_embed_arrow_s",
        "crash_safe_commit_s",
    }
    assert all(seconds > 0 for seconds in paths.values())
    # episodes end at a behaviour boundary: at least the 30 frames asked for, the same count every way
    counts = set()
    for arrow in (True, False):
        wall, cpu, frames = bench.bench_record(tmp_path / f"play_{arrow}", 30, 30, 0, arrow)
        assert frames >= 30 and wall > 0 and cpu > 0
        counts.add(frames)
    counts.add(bench.bench_baseline(30, 30, 0)[2])
    assert len(counts) == 1
