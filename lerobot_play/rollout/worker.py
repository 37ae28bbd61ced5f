"""One shard of a rollout run: its waves of episodes, stepped in lockstep and written episode by episode.

A shard writes its own LeRobotDataset through :class:`~lerobot_play.datasets.writer.PlayDatasetWriter`
(so it is a valid dataset after every completed episode) and a small progress file next to it
(``<shard>.json``: dropped episodes and why, restore failures, whether the shard is complete).

Resume: the episodes already in the shard are known from their per-frame ``episode_seed`` (see
:mod:`.plan`), the dropped ones from the progress file. Waves whose episodes are all done are skipped; a
partial wave is re-run in full with its wave seed (so the frames are exactly those the interrupted run
would have written) and only its missing episodes are written.
"""

from __future__ import annotations

import json
import logging
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.datasets.writer import EPISODE_SEED_KEY as EPISODE_SEED_COLUMN
from lerobot_play.rollout.actors import ActorSpec
from lerobot_play.rollout.env_batch import BatchEnv, EnvBatch, EnvFactory, make_playroom_env
from lerobot_play.rollout.plan import RolloutPlan

logger = logging.getLogger(__name__)

PROGRESS_EVERY_STEPS = 10
"""Control steps between progress reports to the caller."""


@dataclass(frozen=True)
class StartStatesSpec:
    """Where episode start states come from.

    Attributes:
        root: a human play dataset, or None for the env's own reset distribution.
        frames: ``"any"`` or ``"episode_start"`` (see :data:`.initial_states.FRAME_CHOICES`).
    """

    root: str | None = None
    frames: str = "any"

    def build(self):
        """The start-state source this spec describes."""
        from lerobot_play.rollout.initial_states import EnvStartStates, HumanStartStates

        if self.root is None:
            return EnvStartStates()
        return HumanStartStates.from_dataset(self.root, self.frames)


@dataclass(frozen=True)
class ShardJob:
    """Everything a worker needs to run one shard (picklable).

    Attributes:
        shard: global shard id.
        root: the shard's dataset directory.
        plan: the run's plan.
        actor: how to build the actor.
        source: ``source`` of the episodes (``features.SOURCES``).
        producer: stored per frame (e.g. the checkpoint path).
        start_states: where start states come from.
        resume: append to an existing shard (else refuse one).
        env_threads: threads stepping the shard's envs.
        make_env: env factory taking the episode length (tests inject instability here).
    """

    shard: int
    root: str
    plan: RolloutPlan
    actor: ActorSpec
    source: str
    producer: str
    start_states: StartStatesSpec = field(default_factory=StartStatesSpec)
    resume: bool = False
    env_threads: int = 1
    make_env: Callable[[int], BatchEnv] = make_playroom_env

    @property
    def progress_path(self) -> Path:
        """The shard's progress file."""
        return Path(self.root).with_suffix(".json")


def read_progress(job: ShardJob) -> dict:
    """The shard's progress file contents (empty progress if there is none)."""
    path = job.progress_path
    if not path.is_file():
        return {"dropped": {}, "restore_failures": 0, "complete": False}
    return json.loads(path.read_text())


def committed_episodes(root: str | Path, plan: RolloutPlan) -> set[int]:
    """Global ids of the plan's episodes already written to the dataset at ``root``.

    Raises:
        ValueError: if the dataset holds episodes that do not belong to ``plan`` (another seed or length).
    """
    import pyarrow.parquet as pq

    root = Path(root)
    files = sorted((root / "data").glob("*/*.parquet")) if (root / "meta" / "info.json").is_file() else []
    done: set[int] = set()
    for path in files:
        seeds = pq.read_table(path, columns=[EPISODE_SEED_COLUMN]).column(EPISODE_SEED_COLUMN).to_pylist()
        for seed in {s[0] if isinstance(s, list) else s for s in seeds}:
            episode = plan.episode_of_seed(int(seed))
            if episode is None:
                raise ValueError(
                    f"{root} holds episode_seed {seed}, which is not an episode of this run (seed={plan.seed}, "
                    f"{plan.num_episodes} episodes); resume with the original --seed/--hours/--episode_seconds"
                )
            done.add(episode)
    return done


def _write_progress(job: ShardJob, progress: dict) -> None:
    path = job.progress_path
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(progress, indent=1, sort_keys=True))
    os.replace(tmp, path)


def run_shard(job: ShardJob, report: Callable[[int], object] | None = None) -> dict:
    """Run every missing episode of ``job.shard`` and write it; returns the shard's progress dict.

    Args:
        job: the shard to run.
        report: called with the number of frames produced since the last call (progress bars).
    """
    from lerobot_play.datasets.writer import PlayDatasetWriter

    report = report or (lambda n: None)
    plan = job.plan
    done = committed_episodes(job.root, plan)
    progress = read_progress(job)
    dropped = {int(k): v for k, v in progress.get("dropped", {}).items()}
    waves = [(w, wave) for w, wave in enumerate(plan.waves(job.shard)) if set(wave) - done - set(dropped)]
    writer = PlayDatasetWriter(
        job.root,
        source=job.source,
        producer=job.producer,
        resume=job.resume,
        provenance={"seed": plan.seed, "shard": job.shard},
    )
    try:
        if waves:
            actor = job.actor.build()
            start_states = job.start_states.build()
            make_env: EnvFactory = lambda: job.make_env(plan.episode_steps)  # noqa: E731
            batch = EnvBatch(
                min(plan.envs_per_shard, max(len(w) for _, w in waves)),
                make_env,
                start_states,
                job.env_threads,
            )
            try:
                for w, wave in waves:
                    todo = set(wave) - done - set(dropped)
                    frames = _run_wave(plan, job.shard, w, wave, batch, actor, report)
                    for i, episode in enumerate(wave):
                        if episode not in todo:
                            continue
                        if batch.alive[i]:
                            _write_episode(writer, plan.episode_seed(episode), *(f[i] for f in frames))
                        else:
                            dropped[episode] = batch.reasons[i]
                            logger.warning(
                                "shard %d: episode %d dropped: %s", job.shard, episode, batch.reasons[i]
                            )
                    progress = _progress(dropped, start_states, progress, complete=False)
                    _write_progress(job, progress)
            finally:
                batch.close()
        progress = _progress(dropped, None, progress, complete=True)
        progress.update(episodes=writer.num_episodes, frames=writer.num_frames)
        _write_progress(job, progress)
    finally:
        writer.close()
    return progress


def _progress(dropped: dict[int, str], start_states, previous: dict, complete: bool) -> dict:
    failures = int(previous.get("restore_failures", 0))
    if start_states is not None:
        failures = max(failures, int(start_states.restore_failures))
    return {
        "dropped": {str(k): v for k, v in sorted(dropped.items())},
        "restore_failures": failures,
        "complete": complete,
    }


def _run_wave(plan: RolloutPlan, shard: int, w: int, wave: list[int], batch: EnvBatch, actor, report):
    """Roll out one wave; returns (state, env_state, action) buffers of shape (n, T, D)."""
    n, steps = len(wave), plan.episode_steps
    buf_state = np.empty((n, steps, F.STATE_DIM), dtype=np.float32)
    buf_env = np.empty((n, steps, F.ENV_DIM), dtype=np.float32)
    buf_action = np.empty((n, steps, F.ACTION_DIM), dtype=np.float32)
    state, env_state = batch.reset_wave([plan.episode_seed(e) for e in wave])
    actor.reset(n, plan.wave_seed(shard, w))
    pending = 0
    for t in range(steps):
        action = actor.act(state, env_state)  # (n, 8)
        buf_state[:, t], buf_env[:, t], buf_action[:, t] = state, env_state, action
        state, env_state = batch.step(action)
        pending += int(batch.alive.sum())
        if t % PROGRESS_EVERY_STEPS == PROGRESS_EVERY_STEPS - 1:
            report(pending)
            pending = 0
    report(pending)
    return buf_state, buf_env, buf_action


def _write_episode(
    writer, episode_seed: int, states: np.ndarray, env_states: np.ndarray, actions: np.ndarray
) -> None:
    writer.start_episode(seed=episode_seed)
    for t in range(len(states)):
        writer.add_frame(states[t], env_states[t], actions[t])
    writer.save_episode()
