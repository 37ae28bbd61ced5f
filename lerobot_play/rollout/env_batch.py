"""Many PlayroomEnvs stepped in lockstep, with the unstable ones dropped from the batch.

:class:`EnvBatch` holds up to ``num_envs`` envs, resets a wave of episodes (one env per episode, via a
start-state source), and steps all live envs with one (n, 8) action array, returning (n, 8) / (n, 11)
observation arrays. An env whose physics goes unstable (the env's ``info["physics_unstable"]``, a
``PhysicsUnstableError``, or a non-finite observation) is marked dead and no longer stepped; the caller
drops its episode. With ``num_threads > 1`` the envs are stepped by a thread pool (``mj_step`` releases
the GIL; the controller's numpy code does not).
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING, Protocol

import numpy as np

from lerobot_play.datasets import features as F

if TYPE_CHECKING:
    from lerobot_play.envs.playroom.env import PlayroomEnv
    from lerobot_play.envs.playroom.physics import PlayroomPhysics


class BatchEnv(Protocol):
    """What an :class:`EnvBatch` uses of its envs (and its start-state source calls ``reset`` on)."""

    physics: PlayroomPhysics

    def step(self, action): ...

    def close(self) -> None: ...


EnvFactory = Callable[[], BatchEnv]
"""Builds one free-play ``PlayroomEnv`` (or a wrapper with the same ``reset``/``step``/``physics``)."""


def make_playroom_env(episode_steps: int) -> PlayroomEnv:
    """A free-play state-only ``PlayroomEnv`` whose episodes last ``episode_steps`` control steps."""
    from lerobot_play.envs.playroom.env import PlayroomEnv

    return PlayroomEnv(task=None, obs_type="state", render_mode=None, max_episode_steps=episode_steps)


class EnvBatch:
    """A fixed pool of envs for waves of episodes.

    Args:
        num_envs: envs in the pool (the largest wave).
        make_env: factory of one env.
        start_states: object with ``reset(env, episode_seed)`` (see :mod:`.initial_states`).
        num_threads: threads stepping the envs (1 = step in the calling thread).
    """

    def __init__(self, num_envs: int, make_env: EnvFactory, start_states, num_threads: int = 1):
        if num_envs < 1:
            raise ValueError(f"num_envs: expected >= 1, got {num_envs}")
        if num_threads < 1:
            raise ValueError(f"env_threads: expected >= 1, got {num_threads}")
        self.envs = [make_env() for _ in range(num_envs)]
        self.start_states = start_states
        self.n = 0
        self.alive = np.zeros(0, dtype=bool)
        self.reasons: list[str] = []
        self.state = np.zeros((num_envs, F.STATE_DIM), dtype=np.float32)
        self.env_state = np.zeros((num_envs, F.ENV_DIM), dtype=np.float32)
        self._pool = ThreadPoolExecutor(num_threads) if num_threads > 1 else None
        self._chunks = [list(range(i, num_envs, num_threads)) for i in range(num_threads)]

    def reset_wave(self, episode_seeds: list[int]) -> tuple[np.ndarray, np.ndarray]:
        """Reset one env per episode seed; returns views (n, 8), (n, 11) of the first observations."""
        n = len(episode_seeds)
        if not 1 <= n <= len(self.envs):
            raise ValueError(f"episode_seeds: expected 1..{len(self.envs)} seeds, got {n}")
        self.n = n
        self.alive = np.ones(n, dtype=bool)
        self.reasons = [""] * n
        for i, seed in enumerate(episode_seeds):
            env = self.envs[i]
            self.start_states.reset(env, int(seed))
            env.physics.read_observation(self.state[i], self.env_state[i])
            self._check_finite(i)
        return self.state[:n], self.env_state[:n]

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Step every live env with its row of ``actions`` (n, 8); returns the new observations (views)."""
        if actions.shape != (self.n, F.ACTION_DIM):
            raise ValueError(f"actions: expected shape ({self.n}, {F.ACTION_DIM}), got {actions.shape}")
        if self._pool is None:
            self._step_range(range(self.n), actions)
        else:
            chunks = [[i for i in c if i < self.n] for c in self._chunks]
            list(self._pool.map(lambda c: self._step_range(c, actions), chunks))
        return self.state[: self.n], self.env_state[: self.n]

    def _step_range(self, indices, actions: np.ndarray) -> None:
        from lerobot_play.envs.playroom.physics import PhysicsUnstableError

        alive = self.alive
        for i in indices:
            if not alive[i]:
                continue
            try:
                obs, _, _, _, info = self.envs[i].step(actions[i])
            except PhysicsUnstableError as err:
                self._kill(i, str(err))
                continue
            if info.get("physics_unstable"):
                self._kill(i, info.get("unstable_reason") or "physics unstable")
                continue
            self.state[i] = obs[F.ENV_KEY_STATE]
            self.env_state[i] = obs[F.ENV_KEY_ENV_STATE]
            self._check_finite(i)

    def _check_finite(self, i: int) -> None:
        if not (np.isfinite(self.state[i]).all() and np.isfinite(self.env_state[i]).all()):
            self._kill(i, "non-finite observation")

    def _kill(self, i: int, reason: str) -> None:
        self.alive[i] = False
        self.reasons[i] = reason
        self.state[i] = 0.0  # the actor keeps seeing this row: keep its input finite
        self.env_state[i] = 0.0

    def close(self) -> None:
        """Close the envs and the thread pool."""
        if self._pool is not None:
            self._pool.shutdown()
        for env in self.envs:
            env.close()
