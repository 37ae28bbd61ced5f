"""Shared by the closed-loop diagnostics: one rollout from a held-out suite instance, as ``lerobot-eval`` runs it.

The env is built for that one instance (instance start, goal observation, 240 steps, ending at the first
successful step) and reset with seed 0. ``make_step(first_obs)`` returns the per-step actor
``step(obs) -> action``, so an actor can reset its own state (an RNN, a solver) from the first observation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.envs.playroom.env import PlayroomEnv

STEPS = 240
"""Control steps per rollout (8 s at 30 Hz, the eval episode length)."""

Step = Callable[[dict], np.ndarray]


@dataclass
class Rollout:
    observations: list[dict]
    """The env observations before each step, then the last one: ``len(actions) + 1`` of them."""
    actions: np.ndarray
    """(T, 8) the actions taken."""
    success_at: int | None
    """Index of the step after which the task's predicate held, None if it never did."""
    goal: np.ndarray
    """(19,) the instance's goal state."""

    def states(self) -> np.ndarray:
        """(T + 1, 19) float64 robot + environment state of every observation."""
        return np.stack(
            [np.concatenate([o[F.ENV_KEY_STATE], o[F.ENV_KEY_ENV_STATE]]) for o in self.observations]
        ).astype(np.float64)


def rollout(task: str, instance, make_step: Callable[[dict], Step], steps: int = STEPS) -> Rollout:
    """Run ``make_step``'s actor from ``instance``'s start until success, instability or ``steps`` steps."""
    env = PlayroomEnv(task=task, instances=[instance], max_episode_steps=steps, render_mode=None)
    obs, _ = env.reset(seed=0)
    step = make_step(obs)
    observations, actions, success_at = [obs], [], None
    for t in range(steps):
        action = step(obs)
        obs, _, terminated, truncated, info = env.step(action)
        observations.append(obs)
        actions.append(action)
        if info["is_success"]:
            success_at = t
        if success_at is not None or terminated or truncated:
            break
    goal = env.goal.astype(np.float64)
    env.close()
    return Rollout(
        observations, np.asarray(actions, dtype=np.float32).reshape(-1, F.ACTION_DIM), success_at, goal
    )
