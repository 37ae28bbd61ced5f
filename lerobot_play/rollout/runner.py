"""A rollout run: shards in worker processes, a progress bar, resume, and the merge into one dataset.

Layout of ``output_dir``::

    run.json                 what the run makes (plan, actor, source, start states); a resume must match
    shards/shard-00000/      one LeRobotDataset per shard, valid after every completed episode
    shards/shard-00000.json  the shard's progress (dropped episodes, restore failures, complete)
    dataset/                 all shards merged with LeRobot's own ``merge_datasets`` (when complete)

One machine: ``num_workers`` processes, one shard each (``spawn`` start method, one torch thread each).
Several machines (``torchrun`` / ``accelerate launch`` set ``RANK`` / ``WORLD_SIZE``): rank ``r`` runs
shards ``r * num_workers ... r * num_workers + num_workers - 1`` of the same plan with disjoint seeds, and
does not merge; afterwards one process runs the same command with ``--merge=only`` over the shared (or
gathered) ``output_dir/shards``.
"""

from __future__ import annotations

import json
import logging
import multiprocessing as mp
import shutil
import time
from collections.abc import Callable
from concurrent.futures import FIRST_EXCEPTION, ProcessPoolExecutor, wait
from dataclasses import dataclass, field, replace
from pathlib import Path

from lerobot_play.rollout.actors import ActorSpec
from lerobot_play.rollout.env_batch import BatchEnv, make_playroom_env
from lerobot_play.rollout.plan import RolloutPlan, shards_of_rank
from lerobot_play.rollout.worker import (
    ShardJob,
    StartStatesSpec,
    committed_episodes,
    read_progress,
    run_shard,
)

logger = logging.getLogger(__name__)

MERGE_CHOICES = ("auto", "only", "never")
"""``auto``: merge when this process ran every shard; ``only``: just merge finished shards; ``never``."""
RUN_FILE = "run.json"
SHARDS_DIR = "shards"
DATASET_DIR = "dataset"
POLL_S = 0.5
"""Seconds between progress-bar updates while worker processes run."""


@dataclass(frozen=True)
class RunSpec:
    """A rollout run (see the module docstring for the layout).

    Attributes:
        output_dir: where shards, run file and merged dataset go.
        plan: the episode plan of the whole run.
        actor: what acts.
        source: ``source`` column of every episode.
        producer: ``producer`` column (e.g. the checkpoint path).
        start_states: where episode start states come from.
        num_workers: worker processes (= shards) of this rank.
        rank: this process's rank (``RANK``).
        world_size: processes over all machines (``WORLD_SIZE``).
        resume: continue an interrupted run in ``output_dir``.
        env_threads: threads stepping each worker's envs.
        merge: one of :data:`MERGE_CHOICES`.
        make_env: env factory taking the episode length (test hook).
    """

    output_dir: Path
    plan: RolloutPlan
    actor: ActorSpec
    source: str
    producer: str
    start_states: StartStatesSpec = field(default_factory=StartStatesSpec)
    num_workers: int = 1
    rank: int = 0
    world_size: int = 1
    resume: bool = False
    env_threads: int = 1
    merge: str = "auto"
    make_env: Callable[[int], BatchEnv] = make_playroom_env

    def __post_init__(self) -> None:
        if self.merge not in MERGE_CHOICES:
            raise ValueError(f"merge: expected one of {list(MERGE_CHOICES)}, got {self.merge!r}")
        if self.plan.num_shards != self.world_size * self.num_workers:
            raise ValueError(
                f"plan.num_shards={self.plan.num_shards} != world_size ({self.world_size}) x num_workers "
                f"({self.num_workers})"
            )

    def run_record(self) -> dict:
        """What identifies the run (compared on resume and across ranks)."""
        return {
            "plan": self.plan.to_dict(),
            "actor": {
                "kind": self.actor.kind,
                "policy_path": self.actor.policy_path,
                "temperature": self.actor.temperature,
            },
            "source": self.source,
            "producer": self.producer,
            "start_states": {"root": self.start_states.root, "frames": self.start_states.frames},
        }

    def shard_root(self, shard: int) -> Path:
        return Path(self.output_dir) / SHARDS_DIR / f"shard-{shard:05d}"


def run(spec: RunSpec) -> dict:
    """Generate this rank's shards (unless ``merge="only"``), then merge if asked; returns a summary."""
    out = Path(spec.output_dir)
    _check_run_file(spec)
    summary: dict = {"output_dir": str(out)}
    if spec.merge != "only":
        summary.update(_generate(spec))
    if spec.merge == "only" or (spec.merge == "auto" and spec.world_size == 1):
        summary["dataset"] = str(merge_shards(spec))
    return summary


def _check_run_file(spec: RunSpec) -> None:
    out = Path(spec.output_dir)
    path = out / RUN_FILE
    record = spec.run_record()
    if path.is_file():
        stored = json.loads(path.read_text())
        if stored != record:
            raise ValueError(
                f"output_dir={out} holds another run ({path}): {stored} != {record}; use a new --output_dir "
                "or the original flags"
            )
        if not spec.resume and spec.merge != "only" and spec.world_size == 1:
            raise FileExistsError(
                f"output_dir={out} already holds this run; pass --resume=true to continue it"
            )
        return
    if spec.resume or spec.merge == "only":
        logger.warning("output_dir=%s has no %s: starting a new run", out, RUN_FILE)
    out.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{RUN_FILE}.tmp.{spec.rank}")
    tmp.write_text(json.dumps(record, indent=1, sort_keys=True))
    tmp.replace(path)


def _jobs(spec: RunSpec) -> list[ShardJob]:
    return [
        ShardJob(
            shard=s,
            root=str(spec.shard_root(s)),
            plan=spec.plan,
            actor=spec.actor,
            source=spec.source,
            producer=spec.producer,
            start_states=spec.start_states,
            resume=spec.resume,
            env_threads=spec.env_threads,
            make_env=spec.make_env,
        )
        for s in shards_of_rank(spec.rank, spec.world_size, spec.num_workers)
    ]


def _generate(spec: RunSpec) -> dict:
    from tqdm import tqdm

    jobs = _jobs(spec)
    for job in jobs:
        Path(job.root).parent.mkdir(parents=True, exist_ok=True)
    plan = spec.plan
    todo = sum(len(plan.shard_episodes(j.shard)) - len(committed_episodes(j.root, plan)) for j in jobs)
    start = time.perf_counter()
    with tqdm(
        total=todo * plan.episode_steps, unit="frame", unit_scale=True, desc=f"{spec.source} play"
    ) as bar:
        if len(jobs) == 1:
            results = [run_shard(jobs[0], report=bar.update)]
        else:
            results = _run_processes(jobs, bar)
    seconds = time.perf_counter() - start
    made = bar.n
    return {
        "shards": [j.shard for j in jobs],
        "episodes": sum(r["episodes"] for r in results),
        "frames": sum(r["frames"] for r in results),
        "dropped_episodes": sum(len(r["dropped"]) for r in results),
        "restore_failures": sum(r["restore_failures"] for r in results),
        "frames_this_run": made,
        "seconds": round(seconds, 2),
        "frames_per_s": round(made / seconds, 1) if seconds > 0 else 0.0,
    }


_COUNTER = None


def _init_worker(counter) -> None:
    global _COUNTER
    import torch

    torch.set_num_threads(1)
    _COUNTER = counter


def _run_in_worker(job: ShardJob) -> dict:
    def report(n: int) -> None:
        counter = _COUNTER
        if counter is None:
            raise RuntimeError("_run_in_worker: the pool's initializer (_init_worker) did not run")
        with counter.get_lock():
            counter.value += n

    return run_shard(job, report=report)


def _run_processes(jobs: list[ShardJob], bar) -> list[dict]:
    ctx = mp.get_context("spawn")
    counter = ctx.Value("q", 0)
    with ProcessPoolExecutor(
        len(jobs), mp_context=ctx, initializer=_init_worker, initargs=(counter,)
    ) as pool:
        futures = [pool.submit(_run_in_worker, job) for job in jobs]
        pending = set(futures)
        while pending:
            finished, pending = wait(pending, timeout=POLL_S, return_when=FIRST_EXCEPTION)
            bar.update(counter.value - bar.n)
            for f in finished:
                err = f.exception()
                if err is not None:
                    for other in pending:
                        other.cancel()
                    raise err
        bar.update(counter.value - bar.n)
        return [f.result() for f in futures]


def merge_shards(spec: RunSpec) -> Path:
    """Merge every shard of the run into ``output_dir/dataset`` with ``lerobot.datasets.merge_datasets``.

    Raises:
        RuntimeError: naming the shards that are missing or not complete.
    """
    from lerobot.datasets import LeRobotDataset, merge_datasets

    out = Path(spec.output_dir)
    jobs = [
        replace(_jobs(spec)[0], shard=s, root=str(spec.shard_root(s))) for s in range(spec.plan.num_shards)
    ]
    incomplete = [j.shard for j in jobs if not read_progress(j).get("complete")]
    if incomplete:
        raise RuntimeError(f"cannot merge {out}: shards {incomplete} are missing or not complete")
    roots = [Path(j.root) for j in jobs if read_progress(j).get("episodes", 0) > 0]
    if not roots:
        raise RuntimeError(f"cannot merge {out}: every episode was dropped")
    target, tmp = out / DATASET_DIR, out / f".{DATASET_DIR}.merging"
    shutil.rmtree(tmp, ignore_errors=True)
    datasets = [LeRobotDataset(f"local/{r.name}", root=r, video_backend="pyav") for r in roots]
    merge_datasets(datasets, output_repo_id=f"local/{out.name}", output_dir=tmp)
    shutil.rmtree(target, ignore_errors=True)
    tmp.rename(target)
    return target
