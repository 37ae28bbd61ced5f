"""Record play (the scripted operator, or any action source) into a play dataset, far faster than real time.

The scene runs continuously: behaviours chain without resets, and episodes are cut at the first behaviour
boundary after ``episode_seconds`` (hard cap: ``episode_seconds + MAX_OVERRUN_S``). The scene is reset
only when the physics becomes unstable (that episode is discarded), or at the end of an episode after
which the scene is stuck (:mod:`lerobot_play.datasets.stuck_scene`: the block has not moved for
``STUCK_S``, or has lain in the drawer for ``DRAWER_STUCK_S``), as a person would tidy up.

Seeds: the run's ``seed`` and the number of episodes already in the dataset (non-zero when resuming)
make one ``numpy.random.SeedSequence``; its first word seeds the operator and the draw of the env's scene
reset seeds. Each episode stores, per frame as ``episode_seed``, the seed of the scene reset it started
from (``env.reset(seed=episode_seed)`` reproduces that scene): episodes that chain without a reset share
it, each reset gives a new one. Re-running with the same seed reproduces the same data; a
resumed run continues with new data instead of repeating the old.

Every frame also stores what the operator was doing when it chose the frame's action: its ``behaviour`` (a
task name, a free-play or skill behaviour, ``rest``, ``tidy_*``) and ``attempt_index`` (which behaviour of
the run, counting from 0; it changes exactly where ``new_behaviour`` is True).

Execution noise (``execution_noise``, DART): the robot executes the operator's position action plus
Gaussian noise, the dataset stores the operator's action, and the operator sees where the controller's
target really went, so the data shows corrections from states just off the operator's path. A person's
play is full of such corrections; a script's is not, and policies cloned from clean scripted data drift
off it and never recover (see ``docs/results/execution_noise.md``).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol, cast

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.datasets.stuck_scene import StuckWatch

if TYPE_CHECKING:
    from lerobot_play.envs.playroom.env import PlayroomEnv

logger = logging.getLogger(__name__)

MAX_OVERRUN_S = 15.0
"""An episode ends at most this long after ``episode_seconds`` even mid-behaviour (s)."""
NOISE_STREAM = 1
"""Second word of the execution-noise RNG's seed (the first is the stream seed)."""


@dataclass
class RecordStats:
    """What a recording produced."""

    episodes: int = 0
    frames: int = 0
    discarded_frames: int = 0
    resets: int = 0
    behaviours: dict[str, int] = field(default_factory=dict)


def stream_seed(seed: int, first_episode: int) -> int:
    """The seed of a recording stream that starts at episode ``first_episode`` of a dataset."""
    return int(np.random.SeedSequence([int(seed), int(first_episode)]).generate_state(1)[0])


def make_play_env(cameras: tuple[str, ...] = (), image_size: tuple[int, int] = (128, 128)) -> PlayroomEnv:
    """A free-play Playroom (no task, no time limit) that keeps running through successes."""
    from lerobot_play.envs.playroom.env import PlayroomEnv
    from lerobot_play.envs.playroom.physics import CAMERAS

    return PlayroomEnv(
        task=None,
        obs_type="pixels_state" if cameras else "state",
        max_episode_steps=2**31 - 1,
        cameras=tuple(cameras) or CAMERAS[:1],
        image_size=image_size,  # PlayroomEnv checks it (2 ints) and keeps it as a tuple
        terminate_on_success=False,
    )


class PlayWriter(Protocol):
    """What :func:`record_play` writes into: a :class:`PlayDatasetWriter`, or a stand-in with its methods."""

    @property
    def camera_names(self) -> tuple[str, ...]: ...

    @property
    def num_episodes(self) -> int: ...

    def start_episode(self, seed: int) -> None: ...

    def add_frame(
        self,
        state: np.ndarray,
        environment_state: np.ndarray,
        action: np.ndarray,
        images: dict[str, np.ndarray] | None = None,
        *,
        behaviour: str | None = None,
        attempt_index: int | None = None,
    ) -> None: ...

    def save_episode(self) -> int: ...

    def discard_episode(self) -> None: ...


class PlayOperatorLike(Protocol):
    """What :func:`record_play` drives (a :class:`~lerobot_play.operators.play_operator.PlayOperator`)."""

    @property
    def new_behaviour(self) -> bool:
        """True when the last action started a new behaviour."""
        ...

    def reset(self, agent_pos: np.ndarray, environment_state: np.ndarray) -> None: ...

    def act(self, agent_pos: np.ndarray, environment_state: np.ndarray) -> np.ndarray: ...


class _Resyncable(PlayOperatorLike, Protocol):
    """An operator that takes the controller's true position target back (for execution noise)."""

    def sync_position_target(self, target: np.ndarray) -> None: ...


def record_play(
    writer: PlayWriter,
    total_frames: int,
    episode_frames: int,
    seed: int,
    env=None,
    operator_factory: Callable[[int], PlayOperatorLike] | None = None,
    progress: Callable[[int], object] | None = None,
    execution_noise: float = 0.0,
) -> RecordStats:
    """Record ``total_frames`` committed frames of operator play into ``writer``.

    Args:
        writer: an open :class:`PlayDatasetWriter` (its cameras decide whether images are stored).
        total_frames: frames to commit in this run (whole episodes; the last one may be shorter).
        episode_frames: target episode length (frames); cut at the next behaviour boundary.
        seed: the run seed (see the module docstring).
        env: a free-play env (default :func:`make_play_env` with the writer's cameras).
        operator_factory: ``seed -> operator`` with ``reset(agent_pos, env_state)``, ``act(...)`` and
            ``new_behaviour`` (True when the last action started a new behaviour) (default :class:`~lerobot_play.operators.play_operator.PlayOperator`).
        progress: called with the number of frames stepped since the last call.
        execution_noise: std (m per step) of Gaussian noise added to the *executed* position action (DART,
            Laskey et al. 2017); the dataset keeps the operator's own action, and the operator is re-synced
            to the controller's true target after every step, so its next action corrects the slip. 0 = off.
    """
    if total_frames < 1 or episode_frames < 1:
        raise ValueError(f"total_frames={total_frames} and episode_frames={episode_frames} must be >= 1")
    if not 0.0 <= execution_noise <= F.MAX_EXECUTION_NOISE:
        raise ValueError(
            f"execution_noise={execution_noise}: expected 0..{F.MAX_EXECUTION_NOISE} (m per step)"
        )
    if operator_factory is None:
        from lerobot_play.operators.play_operator import PlayOperator

        operator_factory = lambda s: PlayOperator(seed=s)  # noqa: E731
    env = env if env is not None else make_play_env(writer.camera_names)
    sseed = stream_seed(seed, writer.num_episodes)
    operator = operator_factory(sseed)
    if execution_noise > 0 and not hasattr(operator, "sync_position_target"):
        raise ValueError(f"execution_noise={execution_noise}: the operator has no sync_position_target()")
    noise_rng = np.random.default_rng([sseed, NOISE_STREAM])
    controller = env.unwrapped.controller if execution_noise > 0 else None
    stats = RecordStats()
    rng = np.random.default_rng(sseed)
    reset_seed = int(rng.integers(2**31))
    obs = _reset(env, operator, reset_seed)
    hard_cap = episode_frames + int(MAX_OVERRUN_S * F.FPS)
    watch = StuckWatch(obs[F.ENV_KEY_ENV_STATE])
    action = None  # computed but not yet applied: it opens the next episode when a cut falls before it
    while stats.frames < total_frames:
        want = min(episode_frames, total_frames - stats.frames)
        writer.start_episode(seed=reset_seed)
        n, unstable = 0, False
        while True:
            state, env_state = obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE]
            if action is None:
                action = operator.act(state, env_state)
                doing = _doing(operator)
            if n >= want and (operator.new_behaviour or n >= hard_cap):
                break  # a natural boundary: this action starts a new behaviour (and the next episode)
            writer.add_frame(state, env_state, action, obs.get(F.ENV_KEY_PIXELS), **doing)
            if controller is None:
                obs, _, terminated, _, info = env.step(action)
            else:
                executed = action.copy()
                executed[:3] += noise_rng.normal(0.0, execution_noise, 3)
                obs, _, terminated, _, info = env.step(executed)
                cast(_Resyncable, operator).sync_position_target(controller.target_pos)  # checked above
            action = None
            n += 1
            watch.update(obs[F.ENV_KEY_ENV_STATE])
            if terminated:
                unstable = True
                logger.warning(
                    "physics unstable (%s): discarding a %d-frame episode", info["unstable_reason"], n
                )
                break
        if progress is not None:
            progress(n)
        if unstable:
            writer.discard_episode()
            stats.discarded_frames += n
        else:
            writer.save_episode()
            stats.episodes += 1
            stats.frames += n
        stuck = "" if unstable else watch.stuck()
        if unstable or stuck:
            if stuck:
                logger.info("resetting the scene: %s", stuck)
            reset_seed = int(rng.integers(2**31))
            obs = _reset(env, operator, reset_seed)
            action = None
            stats.resets += 1
            watch.restart(obs[F.ENV_KEY_ENV_STATE])
    stats.behaviours = dict(getattr(operator, "started", {}))
    return stats


def _doing(operator) -> dict:
    """The ``behaviour`` and ``attempt_index`` columns of the frame of the operator's last action (none
    for an operator without them: the writer's defaults)."""
    behaviour, index = getattr(operator, "behaviour", None), getattr(operator, "attempt_index", None)
    return {} if behaviour is None or index is None else {"behaviour": behaviour, "attempt_index": index}


def _reset(env, operator, env_seed: int) -> dict:
    obs, _ = env.reset(seed=env_seed)
    operator.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    return obs
