"""Evaluation throughput: stock ``lerobot-eval`` of a CPU LMP in one process and sharded over 2 processes,
against the same episodes with a constant action.

The same episodes (``--tasks`` x ``--episodes`` of the neutral suite, ``--batch_size`` envs per task, 240
steps each unless the policy succeeds first, ``--seed=1000``), measured in one run:

1. constant: LeRobot's own vector envs (``make_env``, in this process) stepped with the zero action, no
   policy: the env's cost. Both sides leave the overview map out (``--env.overview=false``, what
   ``lerobot-play eval`` and the pipeline do when they render no video); ``--overview`` draws it on both
   sides instead (a stock ``lerobot-eval`` with videos);
2. one process: ``python -m lerobot_play.pipeline.eval_cli`` (stock ``lerobot_eval.main()``) of an LMP of the
   CPU size (``configs/train_lmp_cpu.json`` with the pipeline's LMP overrides, trained for
   ``--train_steps`` on a short recording: the cost per step does not depend on how well it acts). Timed
   twice: its ``eval_info.json`` ``overall.eval_s`` (the rollouts only) and the wall time of the whole
   command (interpreter start, imports, env and policy set-up, rollouts, ``eval_info.json``);
3. sharded: ``python -m lerobot_play.cli eval --shards=2`` with the same flags (two forks of that process
   running ``eval_cli``, one torch thread each, taking the tasks one at a time from a shared queue, merged
   into one ``eval_info.json``): the wall time of the whole command, the parent's start-up (it imports the
   plugin and ``lerobot_eval`` once, before it forks the shards, which do not import them again), each shard's
   own set-up (flag parsing, env and policy) and the merge included. Its per-task results must equal the
   one-process run's (checked; the benchmark fails otherwise);
4. the bound: the constant-action episodes of 1. in one process and split over 2 processes that start
   stepping together (envs built first, in spawned interpreters), ``parallel_ceiling`` = one
   / two: what two processes of pure env work gain on this machine (two vCPUs need not scale by 2: shared
   caches, memory bandwidth, host SMT). ``--no_ceiling`` skips it.

Every process runs with ``OMP_NUM_THREADS=1``. Prints the times, then ``eval_efficiency=<constant s /
one-process eval_s>`` and, last, ``eval_parallel_speedup=<one-process wall s / sharded wall s>`` (wall time
for both, so each side pays its process start-up). LeRobot's async envs (``--eval.use_async_envs=true``,
``eval_parallel_speedup=0.166`` against one process in the last run that measured them) are timed only with
``--async_envs``, as an extra line that is not part of the ratio.

    .venv/bin/python benchmarks/eval_throughput.py [--tasks=all] [--episodes=20] [--batch_size=10] [--async_envs]
        [--policy_path=results/goal_recipe/lmp_cpu/pretrained_model] [--no_ceiling] [--overview]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
LMP_OVERRIDES = (
    "--policy.latent_dim=32",
    "--policy.posterior_hidden_size=128",
    "--policy.prior_hidden_size=128",
    "--policy.decoder_hidden_size=128",
    "--policy.action_head=gaussian",
)
ENV = {**os.environ, "HF_HUB_OFFLINE": "1", "CUDA_VISIBLE_DEVICES": "", "OMP_NUM_THREADS": "1"}


def _run(args: list[str]) -> None:
    out = subprocess.run(args, capture_output=True, text=True, env=ENV)
    if out.returncode:
        sys.exit(f"{args[0]} failed:\n{out.stderr[-3000:]}")


def make_checkpoint(work: Path, train_steps: int) -> Path:
    play = work / "play"
    _run([str(BIN / "lerobot-play"), "record", f"--output_dir={play}", "--minutes=1", "--seed=0"])
    out = work / "lmp"
    _run(
        [
            str(BIN / "lerobot-train"),
            f"--config_path={REPO / 'configs' / 'train_lmp_cpu.json'}",
            "--dataset.repo_id=local/play",
            f"--dataset.root={play}",
            f"--steps={train_steps}",
            f"--save_freq={train_steps}",
            "--batch_size=8",
            "--policy.device=cpu",
            "--trackio.enable=false",
            *LMP_OVERRIDES,
            f"--output_dir={out}",
        ]
    )
    return out / "checkpoints" / "last" / "pretrained_model"


def _step_constant(envs: dict, episodes: int, batch_size: int) -> int:
    """Step every task's vector env through ``episodes`` episodes with the zero action; the env steps."""
    steps = 0
    for suite in envs.values():
        vec = suite[0]
        for first in range(0, episodes, batch_size):
            vec.reset(seed=1000 + first)
            action = np.zeros((batch_size, *vec.single_action_space.shape), dtype=np.float32)
            done = np.zeros(batch_size, dtype=bool)
            while not done.all():
                _, _, terminated, truncated, _ = vec.step(action)
                steps += int((~done).sum())
                done |= terminated | truncated
        vec.close()
    return steps


def _make_envs(tasks: str, batch_size: int, overview: bool) -> dict:
    from lerobot.envs.factory import make_env

    import lerobot_play  # noqa: F401
    from lerobot_play.envs.playroom.config import PlayroomEnvConfig

    return make_env(PlayroomEnvConfig(task=tasks, overview=overview), n_envs=batch_size)


def constant_seconds(tasks: str, episodes: int, batch_size: int, overview: bool) -> tuple[float, int]:
    """Wall time and env steps of the episodes stepped with the zero action in LeRobot's vector envs."""
    envs = _make_envs(tasks, batch_size, overview)
    start = time.perf_counter()
    steps = _step_constant(envs, episodes, batch_size)
    return time.perf_counter() - start, steps


def _ceiling_worker(tasks: str, episodes: int, batch_size: int, overview: bool, barrier, results) -> None:
    envs = _make_envs(tasks, batch_size, overview)  # built before the barrier: only the stepping is timed
    barrier.wait()
    start = time.perf_counter()
    _step_constant(envs, episodes, batch_size)
    results.put(time.perf_counter() - start)


def parallel_ceiling(tasks: str, episodes: int, batch_size: int, overview: bool) -> tuple[float, float]:
    """The constant-action episodes in one process, then split over 2 processes that start stepping together
    (each task's envs built before the start): (one-process s, 2-process s). Their ratio is what two
    processes of pure env work gain on this machine, the bound of a 2-shard eval's speedup."""
    import multiprocessing

    from lerobot_play.envs.playroom.config import parse_tasks

    names = parse_tasks(tasks)
    ctx = multiprocessing.get_context("spawn")  # fresh interpreters: this process has stepped envs
    seconds = []
    for groups in ([names], [names[0::2], names[1::2]]):
        barrier, results = ctx.Barrier(len(groups)), ctx.Queue()
        procs = [
            ctx.Process(
                target=_ceiling_worker, args=(",".join(g), episodes, batch_size, overview, barrier, results)
            )
            for g in groups
        ]
        for p in procs:
            p.start()
        times = [results.get() for _ in procs]
        for p in procs:
            p.join()
        seconds.append(max(times))
    return seconds[0], seconds[1]


def _eval_flags(
    checkpoint: Path, out: Path, tasks: str, episodes: int, batch: int, overview: bool, async_envs: bool
):
    return [
        f"--env.overview={str(overview).lower()}",
        "--render_episodes=0",
        f"--policy.path={checkpoint}",
        "--env.type=playroom",
        f"--env.task={tasks}",
        f"--eval.n_episodes={episodes}",
        f"--eval.batch_size={batch}",
        f"--eval.use_async_envs={str(async_envs).lower()}",
        "--policy.device=cpu",
        "--seed=1000",
        f"--output_dir={out}",
    ]


def timed_eval(command: list[str], out: Path) -> tuple[float, dict]:
    """Wall seconds of ``command`` (a whole eval, start-up included) and the ``eval_info.json`` it wrote."""
    start = time.perf_counter()
    _run(command)
    return time.perf_counter() - start, json.loads((out / "eval_info.json").read_text())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tasks", default="all")
    parser.add_argument("--episodes", type=int, default=20, help="episodes per task")
    parser.add_argument("--batch_size", type=int, default=10, help="envs per task")
    parser.add_argument("--train_steps", type=int, default=2)
    parser.add_argument(
        "--policy_path",
        type=Path,
        default=None,
        help="evaluate this checkpoint instead of a freshly trained one, e.g. the committed "
        "results/goal_recipe/lmp_cpu/pretrained_model: its episodes end at success, so tasks take unequal "
        "times (what the shards' queue balances); eval_efficiency is then not printed (the constant action "
        "steps every episode to the end)",
    )
    parser.add_argument("--async_envs", action="store_true", help="also time LeRobot's async envs")
    parser.add_argument(
        "--overview",
        action="store_true",
        help="draw the overview map on both sides (--env.overview=true, what an eval with videos pays), "
        "instead of leaving it out as lerobot-play's evals without videos do",
    )
    parser.add_argument(
        "--no_ceiling",
        action="store_true",
        help="skip the 2-process constant-action bound (parallel_ceiling)",
    )
    args = parser.parse_args()
    sizes = (args.tasks, args.episodes, args.batch_size, args.overview)
    python = [str(BIN / "python"), "-m"]
    with tempfile.TemporaryDirectory(prefix="eval_throughput_") as tmp:
        work = Path(tmp)
        checkpoint = args.policy_path or make_checkpoint(work, args.train_steps)
        const_s, steps = constant_seconds(*sizes)
        ceiling = None if args.no_ceiling else parallel_ceiling(*sizes)
        one_flags = _eval_flags(checkpoint, work / "one", *sizes, False)
        one_s, one = timed_eval([*python, "lerobot_play.pipeline.eval_cli", *one_flags], work / "one")
        two_flags = _eval_flags(checkpoint, work / "two", *sizes, False)
        two_s, two = timed_eval([*python, "lerobot_play.cli", "eval", "--shards=2", *two_flags], work / "two")
        if args.async_envs:
            async_flags = _eval_flags(checkpoint, work / "async", *sizes, True)
            async_s, _ = timed_eval([*python, "lerobot_play.pipeline.eval_cli", *async_flags], work / "async")
    if two["per_task"] != one["per_task"]:
        sys.exit("the sharded eval's per-task results differ from the one-process eval's")
    n, eval_s = one["overall"]["n_episodes"], float(one["overall"]["eval_s"])
    print(
        f"{n} episodes, {steps} env steps with the constant action; overview map {'on' if args.overview else 'off'}; "
        f"cpus={os.cpu_count()} load={os.getloadavg()[0]:.1f}"
    )
    print(f"constant action        : {const_s:7.1f} s ({steps / const_s:,.0f} env steps/s)")
    print(f"one process, rollouts  : {eval_s:7.1f} s (overall.eval_s)")
    print(f"one process, wall      : {one_s:7.1f} s")
    print(f"2 shards, wall         : {two_s:7.1f} s (same per-task results)")
    if args.async_envs:
        print(f"async envs, wall       : {async_s:7.1f} s")
    if ceiling is not None:
        print(
            f"constant action, 1 vs 2 processes: {ceiling[0]:.1f} s vs {ceiling[1]:.1f} s "
            f"(parallel_ceiling={ceiling[0] / ceiling[1]:.3f}: what 2 processes of env work gain here)"
        )
    if args.policy_path is None:
        print(f"eval_efficiency={const_s / eval_s:.3f}")
    print(f"eval_parallel_speedup={one_s / two_s:.3f}")


if __name__ == "__main__":
    main()
