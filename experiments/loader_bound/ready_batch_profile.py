"""Where the main process's time goes when it takes a ready batch from lerobot-train's DataLoader.

Builds the loader exactly as ``benchmarks/goal_train_throughput.py`` does (``lerobot-train``'s
``make_dataloaders`` on ``configs/train_<policy>_cpu.json``), lets its worker fill the queue (a busy wait of
30 ms before each pull, longer than the worker needs for a batch), and profiles the ``next()`` calls
(cProfile). Prints the median time of a pull, the tensors per batch, and the calls per batch that hand a
tensor's shared memory over (``socket.connect`` and ``recvmsg``: one file descriptor per tensor, through
Python's ``multiprocessing.resource_sharer``), then the profile's top entries.

    .venv/bin/python experiments/loader_bound/ready_batch_profile.py ROOT [--policy=lmp] [--batch_size=64]
        [--num_workers=1] [--pulls=40]

``ROOT``: a ``lerobot-play record`` dataset (the benchmark's ``--root``).
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import goal_train_throughput as bench  # noqa: E402
import torch  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("root", type=Path)
    parser.add_argument("--policy", default="lmp")
    parser.add_argument("--batch_size", type=int, default=64)
    parser.add_argument("--num_workers", type=int, default=1)
    parser.add_argument("--pulls", type=int, default=40)
    args = parser.parse_args()
    torch.set_num_threads(1)
    *_, loader = bench.build(args.policy, args.root, args.batch_size, args.num_workers)
    batches = iter(loader)
    first = next(batches)
    for _ in range(5):
        next(batches)
    profile, times = cProfile.Profile(), []
    for _ in range(args.pulls):
        bench.busy_wait(0.03)
        t0 = time.perf_counter()
        profile.enable()
        next(batches)
        profile.disable()
        times.append(time.perf_counter() - t0)
    stats = pstats.Stats(profile)
    calls = dict.fromkeys(("connect", "recvmsg"), 0)
    for (_, _, func), (_, ncalls, *_rest) in stats.stats.items():  # type: ignore[attr-defined]
        for name in calls:
            if func == f"<method '{name}' of '_socket.socket' objects>":
                calls[name] += ncalls
    tensors = sum(isinstance(v, torch.Tensor) for v in first.values())
    print(
        f"{args.policy}, batch {args.batch_size}, {args.num_workers} workers: a ready batch takes "
        f"{statistics.median(times) * 1e3:.2f} ms (median of {args.pulls}, profiled); {tensors} tensors per "
        f"batch; per batch {calls['connect'] / args.pulls:.1f} socket connects, "
        f"{calls['recvmsg'] / args.pulls:.1f} recvmsg"
    )
    stats.sort_stats("cumulative").print_stats(16)


if __name__ == "__main__":
    main()
