"""Cloned-play throughput vs. the env alone, on all cores.

Two phases run in the same worker processes (``spawn``, one per core by default, one torch thread each,
started together on a barrier after their imports):

1. env only: each worker steps ``num_envs`` Playroom envs with a constant (zero) action, no policy, no
   writing;
2. cloned: each worker runs one real shard of ``lerobot_play.rollout.worker.run_shard``: a random-init
   Play-BC of the CPU size (``configs/train_play_bc_cpu.json``: 2 x 256 LSTM, 10 logistics, 256 bins),
   one batched policy call per control step, start states from the env, writing through the crash-safe
   episode writer. Its time includes loading the policy, building the envs, resets and writing.

Both phases produce ``--frames`` frames in total. Prints frames/s of both, then ``cloned_fps=<n>`` and, last,
``clone_efficiency=<cloned fps / env-only fps>``.

    .venv/bin/python benchmarks/clone_throughput.py [--frames=100000] [--num_envs=32] [--episode_seconds=60] [--num_workers=0]
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing as mp
import os
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
CPU_CONFIG = REPO / "configs" / "train_play_bc_cpu.json"
NET_FIELDS = (
    "rnn_type",
    "decoder_num_layers",
    "decoder_hidden_size",
    "num_mixture_components",
    "num_action_bins",
)


def save_cpu_play_bc(path: Path) -> Path:
    """A random-init Play-BC of the CPU size with its stock processors (stats from the feature bounds)."""
    import torch
    from lerobot.configs.types import FeatureType, PolicyFeature

    import lerobot_play  # noqa: F401
    from lerobot_play.datasets import features as F
    from lerobot_play.policies.play_bc.configuration_play_bc import PlayBCConfig
    from lerobot_play.policies.play_bc.modeling_play_bc import PlayBCPolicy
    from lerobot_play.policies.play_bc.processor_play_bc import make_play_bc_pre_post_processors

    net = {k: v for k, v in json.loads(CPU_CONFIG.read_text())["policy"].items() if k in NET_FIELDS}
    cfg = PlayBCConfig(
        **net,
        device="cpu",
        push_to_hub=False,
        input_features={
            F.OBS_STATE: PolicyFeature(FeatureType.STATE, (F.STATE_DIM,)),
            F.OBS_ENV_STATE: PolicyFeature(FeatureType.ENV, (F.ENV_DIM,)),
        },
        output_features={F.ACTION: PolicyFeature(FeatureType.ACTION, (F.ACTION_DIM,))},
    )

    def stats(low, high):
        low, high = torch.as_tensor(low), torch.as_tensor(high)
        return {"min": low, "max": high, "mean": (low + high) / 2, "std": (high - low) / 4}

    all_stats = {
        F.OBS_STATE: stats(F.STATE_LOW, F.STATE_HIGH),
        F.OBS_ENV_STATE: stats(F.ENV_LOW, F.ENV_HIGH),
        F.ACTION: stats(F.ACTION_LOW / 4, F.ACTION_HIGH / 4),
    }
    torch.manual_seed(0)
    pre, post = make_play_bc_pre_post_processors(cfg, dataset_stats=all_stats)
    PlayBCPolicy(cfg).save_pretrained(path)
    pre.save_pretrained(path)
    post.save_pretrained(path)
    return path


def _worker(index: int, args: dict, barrier, results) -> None:
    import torch

    torch.set_num_threads(1)
    from lerobot_play.rollout.actors import ActorSpec
    from lerobot_play.rollout.env_batch import EnvBatch, make_playroom_env
    from lerobot_play.rollout.initial_states import EnvStartStates
    from lerobot_play.rollout.plan import RolloutPlan
    from lerobot_play.rollout.worker import ShardJob, run_shard

    steps, n_envs, waves = args["episode_steps"], args["num_envs"], args["waves"]
    # phase 1: env only
    batch = EnvBatch(n_envs, lambda: make_playroom_env(steps), EnvStartStates(), args["env_threads"])
    batch.reset_wave(list(range(index * 1000, index * 1000 + n_envs)))
    zero = np.zeros((n_envs, 8), dtype=np.float32)
    barrier.wait()
    t0 = time.perf_counter()
    frames = 0
    for w in range(waves):
        if w:
            batch.reset_wave(list(range(w * n_envs, (w + 1) * n_envs)))
        for _ in range(steps):
            batch.step(zero)
            frames += int(batch.alive.sum())
    env_s = time.perf_counter() - t0
    batch.close()
    # phase 2: cloned play through the real shard runner
    plan = RolloutPlan(waves * n_envs * args["num_workers"], steps, args["num_workers"], n_envs, seed=0)
    job = ShardJob(
        shard=index,
        root=str(Path(args["out"]) / f"shard-{index:05d}"),
        plan=plan,
        actor=ActorSpec(kind="policy", policy_path=args["policy"]),
        source="cloned",
        producer=args["policy"],
        env_threads=args["env_threads"],
    )
    barrier.wait()
    t0 = time.perf_counter()
    progress = run_shard(job)
    clone_s = time.perf_counter() - t0
    results.put(
        {
            "worker": index,
            "env_frames": frames,
            "env_s": env_s,
            "clone_frames": progress["frames"],
            "clone_s": clone_s,
        }
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=100_000, help="frames per phase, all workers together")
    parser.add_argument("--num_envs", type=int, default=32, help="envs per worker (the policy batch)")
    parser.add_argument("--num_workers", type=int, default=0, help="worker processes (0 = one per core)")
    parser.add_argument("--episode_seconds", type=float, default=60.0, help="the paper's 1-min episodes")
    parser.add_argument("--env_threads", type=int, default=1, help="threads stepping each worker's envs")
    a = parser.parse_args()
    workers = a.num_workers or os.cpu_count() or 1
    steps = round(a.episode_seconds * 30)
    waves = max(1, math.ceil(a.frames / (workers * a.num_envs * steps)))
    with tempfile.TemporaryDirectory(prefix="clone_bench_") as tmp:
        policy = str(save_cpu_play_bc(Path(tmp) / "pretrained_model"))
        args = {
            "episode_steps": steps,
            "num_envs": a.num_envs,
            "waves": waves,
            "num_workers": workers,
            "env_threads": a.env_threads,
            "policy": policy,
            "out": str(Path(tmp) / "shards"),
        }
        ctx = mp.get_context("spawn")
        barrier, results = ctx.Barrier(workers), ctx.Queue()
        procs = [ctx.Process(target=_worker, args=(i, args, barrier, results)) for i in range(workers)]
        for p in procs:
            p.start()
        rows = [results.get() for _ in procs]
        for p in procs:
            p.join()
    env_fps = sum(r["env_frames"] for r in rows) / max(r["env_s"] for r in rows)
    clone_fps = sum(r["clone_frames"] for r in rows) / max(r["clone_s"] for r in rows)
    load = os.getloadavg()[0]
    print(
        f"config: {workers} workers x {a.num_envs} envs, {waves} wave(s) of {steps}-step episodes "
        f"({waves * workers * a.num_envs * steps} frames per phase), env_threads={a.env_threads}, "
        f"{os.cpu_count()} cores, 1-min load average at the end {load:.2f}"
    )
    for r in sorted(rows, key=lambda r: r["worker"]):
        print(
            f"worker {r['worker']}: env-only {r['env_frames'] / r['env_s']:.0f} frames/s, "
            f"cloned {r['clone_frames'] / r['clone_s']:.0f} frames/s"
        )
    print(f"env-only (constant action, no policy, no writing): {env_fps:.0f} frames/s")
    print(f"cloned (Play-BC 2x256 batched + env + crash-safe writing): {clone_fps:.0f} frames/s")
    print(f"cloned_fps={clone_fps:.0f}")
    print(f"clone_efficiency={clone_fps / env_fps:.3f}")


if __name__ == "__main__":
    main()
