"""Flags shared by the rollout commands (``lerobot-play clone`` and ``lerobot-play random``)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

from lerobot_play.datasets.features import FPS
from lerobot_play.rollout.actors import ActorSpec
from lerobot_play.rollout.initial_states import FRAME_CHOICES
from lerobot_play.rollout.plan import RolloutPlan
from lerobot_play.rollout.runner import MERGE_CHOICES, RunSpec
from lerobot_play.rollout.worker import StartStatesSpec

ENV_START_STATES = "env"
"""``--initial_states=env``: the env's own reset distribution instead of human play frames."""


@dataclass
class RolloutConfig:
    """Where, how much, and how parallel.

    Args:
        output_dir: run directory: ``shards/`` while generating, the merged ``dataset/`` at the end (use
            ``--dataset.root=OUTPUT_DIR/dataset`` with stock LeRobot tools).
        hours: play to generate (simulated hours at 30 Hz; rounded up to whole episodes).
        episode_seconds: length of every episode (s); the paper uses one minute.
        seed: run seed; every episode and wave seed derives from it (see ``rollout/plan.py``).
        initial_states: a human play dataset directory to draw episode start states from (the paper's
            protocol), or ``env`` for the env's own reset distribution.
        initial_frames: ``any`` (every human frame is a candidate start) or ``episode_start``.
        num_envs: envs each worker steps together (the batch of one policy call).
        num_workers: worker processes on this machine, one shard each (0 = one per CPU core).
        env_threads: threads stepping each worker's envs (mj_step releases the GIL).
        resume: continue an interrupted run in ``output_dir`` from its completed episodes.
        merge: ``auto`` (merge the shards when this process ran all of them), ``only`` (merge finished
            shards, generate nothing: run it after a multi-machine run), ``never``.
        rank: this process's shard group when running on several machines (default: ``$RANK`` or 0).
        world_size: number of shard groups over all machines (default: ``$WORLD_SIZE`` or 1).
    """

    # Run directory: shards/ while generating, the merged dataset/ at the end.
    output_dir: str = ""
    # Play to generate, simulated hours at 30 Hz (rounded up to whole episodes).
    hours: float = 10.0
    # Length of every episode in seconds (the paper: 60).
    episode_seconds: float = 60.0
    # Run seed; every episode and wave seed derives from it.
    seed: int = 0
    # Human play dataset dir to draw start states from, or "env" for the env's own resets.
    initial_states: str = ""
    # "any" human frame or only "episode_start" frames.
    initial_frames: str = "any"
    # Envs each worker steps together (the batch of one policy call).
    num_envs: int = 64
    # Worker processes on this machine, one shard each (0 = one per CPU core).
    num_workers: int = 0
    # Threads stepping each worker's envs.
    env_threads: int = 1
    # Continue an interrupted run in output_dir from its completed episodes.
    resume: bool = False
    # "auto" (merge when this process ran every shard), "only" (just merge), "never".
    merge: str = "auto"
    # Shard group of this machine (default: $RANK or 0).
    rank: int | None = None
    # Number of shard groups over all machines (default: $WORLD_SIZE or 1).
    world_size: int | None = None

    def __post_init__(self) -> None:
        if not self.output_dir:
            raise ValueError("--output_dir is required: the run directory (shards/ and the merged dataset/)")
        if self.initial_frames not in FRAME_CHOICES:
            raise ValueError(
                f"--initial_frames: expected one of {list(FRAME_CHOICES)}, got {self.initial_frames!r}"
            )
        if self.merge not in MERGE_CHOICES:
            raise ValueError(f"--merge: expected one of {list(MERGE_CHOICES)}, got {self.merge!r}")
        if not (math.isfinite(self.hours) and self.hours > 0):
            raise ValueError(f"--hours={self.hours}: expected a finite number of hours > 0")
        if not (math.isfinite(self.episode_seconds) and round(self.episode_seconds * FPS) >= 1):
            raise ValueError(
                f"--episode_seconds={self.episode_seconds}: expected a finite length of at least one frame "
                f"(>= {1 / FPS:.4f} s)"
            )
        for name in ("num_envs", "env_threads"):
            if getattr(self, name) < 1:
                raise ValueError(f"--{name}: expected >= 1, got {getattr(self, name)}")
        if self.num_workers < 0:
            raise ValueError(f"--num_workers: expected >= 0 (0 = one per core), got {self.num_workers}")
        if self.rank is None:
            self.rank = int(os.environ.get("RANK", 0))
        if self.world_size is None:
            self.world_size = int(os.environ.get("WORLD_SIZE", 1))
        if not 0 <= self.rank < self.world_size:
            raise ValueError(f"--rank: expected 0 <= rank < world_size={self.world_size}, got {self.rank}")
        self.start_states()  # validates --initial_states

    @property
    def workers(self) -> int:
        """Worker processes of this machine."""
        return self.num_workers or (os.cpu_count() or 1)

    def start_states(self) -> StartStatesSpec:
        """The start-state source of ``initial_states``.

        Raises:
            ValueError: if ``initial_states`` is neither ``env`` nor a dataset directory.
        """
        value = self.initial_states
        if value == ENV_START_STATES:
            return StartStatesSpec(None, self.initial_frames)
        if not value or not (Path(value) / "meta" / "info.json").is_file():
            raise ValueError(
                f"--initial_states={value!r}: expected a human play dataset directory (with meta/info.json) "
                f"or {ENV_START_STATES!r}"
            )
        return StartStatesSpec(str(Path(value).resolve()), self.initial_frames)

    def run_spec(self, actor: ActorSpec, source: str, producer: str, make_env=None) -> RunSpec:
        """The :class:`RunSpec` of these flags for ``actor``."""
        rank, world_size = self.rank, self.world_size
        if rank is None or world_size is None:  # __post_init__ reads them from RANK / WORLD_SIZE
            raise ValueError("rank, world_size: not set")
        plan = RolloutPlan.from_duration(
            self.hours, self.episode_seconds, self.seed, world_size * self.workers, self.num_envs
        )
        extra = {} if make_env is None else {"make_env": make_env}
        return RunSpec(
            output_dir=Path(self.output_dir).resolve(),
            plan=plan,
            actor=actor,
            source=source,
            producer=producer,
            start_states=self.start_states(),
            num_workers=self.workers,
            rank=rank,
            world_size=world_size,
            resume=self.resume,
            env_threads=self.env_threads,
            merge=self.merge,
            **extra,
        )
