"""Benchmark: headless play recording speed (scripted operator -> crash-safe LeRobotDataset, no video).

Measures, in one run, on one core (the process is pinned to one CPU):

1. ``record``: ``record_play`` into a fresh dataset (operator + env + writer + per-episode atomic commit);
2. ``baseline``: ``record_play`` into a writer that stores nothing, so it takes the recording's exact steps
   (operator, env, episode cuts and scene resets); and (1) again with LeRobot's own per-row column encoding
   (``PlayDatasetWriter(use_arrow_columns=False)``), to compare the Arrow columns with;
3. the per-episode writer costs on synthetic 1800-frame episodes: stock ``save_episode`` (with LeRobot's
   per-frame ``embed_images`` pass) vs ours without that pass, without and with the Arrow columns
   (:mod:`lerobot_play.datasets.arrow_columns`), and the whole crash-safe commit (save, close shards,
   snapshot, swap).

Prints frames/s for each, the ratio record/baseline, and as its LAST line
``realtime_factor=<simulated seconds per wall second>`` of the recording (1).

``--repeats=N`` runs (2) and (1) alternately N times and reports the median of each: on a machine whose
speed drifts (a shared VM), one baseline and one recording minutes apart can differ by 10 % on their own.
The run with LeRobot's column encoding is made once, before the pairs, so its ratios are single runs.

Usage: ``.venv/bin/python benchmarks/record.py [--minutes=3] [--episode_seconds=60] [--seed=0] [--repeats=1]``
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.datasets.human_play import make_play_env, record_play
from lerobot_play.datasets.writer import PlayDatasetWriter, play_features, sealed_save
from lerobot_play.envs.playroom.state import block_rotation_feature

SYNTHETIC_FRAMES = 1800  # one 60 s episode


def _clock() -> tuple[float, float]:
    return time.perf_counter(), time.process_time()


def bench_record(
    root: Path, frames: int, episode_frames: int, seed: int, use_arrow_columns: bool = True
) -> tuple[float, float, int]:
    def open_writer():
        return PlayDatasetWriter(root, producer="bench", use_arrow_columns=use_arrow_columns)

    return _timed_record(open_writer, frames, episode_frames, seed)


def _timed_record(open_writer, frames: int, episode_frames: int, seed: int) -> tuple[float, float, int]:
    """Wall and CPU seconds of ``record_play`` into ``open_writer()`` (opening and closing it included)."""
    env = make_play_env()
    w0, c0 = _clock()
    with open_writer() as writer:
        stats = record_play(writer, frames, episode_frames, seed, env=env)
    w1, c1 = _clock()
    return w1 - w0, c1 - c0, stats.frames


class _NullWriter:
    """The writer interface :func:`record_play` uses (``human_play.PlayWriter``), storing nothing: the baseline takes the recording's
    exact steps (the same episode cuts and scene resets), so record/baseline is the writer's cost alone."""

    camera_names: tuple[str, ...] = ()

    def __init__(self) -> None:
        self.num_episodes = 0

    def start_episode(self, seed: int, source: str | None = None) -> None:
        pass

    def add_frame(
        self, state, environment_state, action, images=None, *, behaviour=None, attempt_index=None
    ) -> None:
        pass

    def discard_episode(self) -> None:
        pass

    def save_episode(self) -> int:
        self.num_episodes += 1
        return self.num_episodes


def _median_run(runs: list[tuple[float, float, int]]) -> tuple[float, float, int]:
    """The run of median wall-clock throughput (the lower middle one of an even count)."""
    ordered = sorted(runs, key=lambda run: run[2] / run[0])
    return ordered[(len(ordered) - 1) // 2]


def bench_baseline(frames: int, episode_frames: int, seed: int) -> tuple[float, float, int]:
    return _timed_record(lambda: contextlib.nullcontext(_NullWriter()), frames, episode_frames, seed)


def _fill(ds_or_writer, rng: np.random.Generator, writer_api: bool) -> None:
    for _ in range(SYNTHETIC_FRAMES):
        s, e, a = rng.random(F.STATE_DIM), rng.random(F.ENV_DIM), rng.random(F.ACTION_DIM) * 0.01
        if writer_api:
            ds_or_writer.add_frame(s, e, a)
        else:
            ds_or_writer.add_frame(
                {
                    F.OBS_STATE: s.astype(np.float32),
                    F.OBS_ENV_STATE: e.astype(np.float32),
                    F.ACTION: a.astype(np.float32),
                    F.OBS_BLOCK_ROTATION: block_rotation_feature(e),
                    F.SOURCE_KEY: "human",
                    F.EPISODE_SEED_KEY: np.array([0]),
                    F.PRODUCER_KEY: "bench",
                    F.BEHAVIOUR_KEY: "human",
                    F.ATTEMPT_INDEX_KEY: np.array([F.NO_ATTEMPT]),
                    "task": "play",
                }
            )


def bench_writer_paths(tmp: Path, episodes: int = 3) -> dict[str, float]:
    """Seconds per 1800-frame episode: stock save_episode, ours (no embed), full crash-safe commit."""
    from lerobot.datasets import LeRobotDataset

    rng = np.random.default_rng(0)
    out: dict[str, float] = {}
    ds = LeRobotDataset.create("local/s", F.FPS, play_features(), root=tmp / "stock", use_videos=False)
    variants = (
        ("stock_save_episode_s", False, False),
        ("save_episode_no_embed_s", True, False),
        ("save_episode_no_embed_arrow_s", True, True),
    )
    for name, sealed, arrow in variants:
        times = []
        for _ in range(episodes):
            _fill(ds, rng, writer_api=False)
            t = time.perf_counter()
            if sealed:
                with sealed_save(ds, use_arrow_columns=arrow):
                    ds.save_episode()
            else:
                ds.save_episode()
            times.append(time.perf_counter() - t)
        out[name] = float(np.median(times))
    ds.finalize()
    times = []
    with PlayDatasetWriter(tmp / "ours", producer="bench") as writer:
        for ep in range(episodes):
            writer.start_episode(seed=ep)
            _fill(writer, rng, writer_api=True)
            t = time.perf_counter()
            writer.save_episode()
            times.append(time.perf_counter() - t)
    out["crash_safe_commit_s"] = float(np.median(times))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--minutes", type=float, default=3.0)
    parser.add_argument("--episode_seconds", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--cpu", type=int, default=None, help="CPU to pin to (default: the first allowed)")
    parser.add_argument("--repeats", type=int, default=1, help="alternating baseline/record pairs (median)")
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error(f"--repeats={args.repeats}: expected >= 1")
    if hasattr(os, "sched_setaffinity"):
        cpu = args.cpu if args.cpu is not None else min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
    frames, episode_frames = int(args.minutes * 60 * F.FPS), int(args.episode_seconds * F.FPS)
    tmp = Path(tempfile.mkdtemp(prefix="bench_record_"))
    try:
        paths = bench_writer_paths(tmp)
        stock_columns = tmp / "play_stock_columns"
        old_wall, _, old_frames = bench_record(stock_columns, frames, episode_frames, args.seed, False)
        base_runs, rec_runs = [], []
        for i in range(args.repeats):
            base_runs.append(bench_baseline(frames, episode_frames, args.seed))
            rec_runs.append(bench_record(tmp / f"play{i}", frames, episode_frames, args.seed))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    base_wall, base_cpu, base_frames = _median_run(base_runs)
    rec_wall, rec_cpu, rec_frames = _median_run(rec_runs)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(
        f"config: {args.minutes} min of play, {args.episode_seconds} s episodes, seed {args.seed}, no video, 1 core, "
        f"{args.repeats} alternating baseline/record pair(s), median"
    )
    print(f"load average (1 min) during the run: {load:.2f}")
    if args.repeats > 1:
        for name, runs in (("baseline", base_runs), ("record", rec_runs)):
            print(f"{name} runs (frames/s wall, in order): {', '.join(f'{n / w:.0f}' for w, _, n in runs)}")
    for name, value in paths.items():
        print(f"writer per {SYNTHETIC_FRAMES}-frame episode: {name}={value:.3f}")
    print(f"embed_images_speedup={paths['stock_save_episode_s'] / paths['save_episode_no_embed_s']:.1f}")
    print(
        f"arrow_columns_speedup={paths['save_episode_no_embed_s'] / paths['save_episode_no_embed_arrow_s']:.2f}"
    )
    print(
        f"baseline (the recording's steps, no writer): {base_frames / base_wall:.0f} frames/s wall,"
        f" {base_frames / base_cpu:.0f} /s cpu"
    )
    print(
        f"record (operator + env + writer):      {rec_frames / rec_wall:.0f} frames/s wall, {rec_frames / rec_cpu:.0f} /s cpu"
    )
    print(
        f"record, LeRobot's column encoding (one run, before the pairs): {old_frames / old_wall:.0f} frames/s wall"
        f" (record_vs_baseline_throughput={(old_frames / old_wall) / (base_frames / base_wall):.3f})"
    )
    print(f"arrow_columns_record_speedup={(rec_frames / rec_wall) / (old_frames / old_wall):.3f}")
    print(f"record_vs_baseline_throughput={(rec_frames / rec_wall) / (base_frames / base_wall):.3f}")
    print(f"realtime_factor_cpu={rec_frames / F.FPS / rec_cpu:.1f}")
    print(f"realtime_factor={rec_frames / F.FPS / rec_wall:.1f}")


if __name__ == "__main__":
    main()
