"""How fast this machine steps the Playroom, against the machine the pipeline's stage costs were measured on.

The cost tables of :mod:`~lerobot_play.pipeline.costs` hold the stage times of one machine. Stages whose time
is env steps (recording, cloned and random play, evaluation) scale with the env's step time, which differs
2x between the 2-core boxes measured (AMD EPYC Zen 3: 337 us, Zen 5: 162 us, ``benchmarks/env_step.py``).
:func:`env_speed_factor` times a short free-play episode here with the benchmark's statistic (each step's
minimum over interleaved repetitions, then the mean) and divides by the reference machine's value, so the
plan of an env-bound stage is its table cost times that factor. About 0.2 s, once per process.
"""

from __future__ import annotations

import functools
import time

REFERENCE_ENV_STEP_US = 158.5
""":func:`env_step_us` on the machine of the cost tables (2-core AMD EPYC Zen 5 beside two 1-thread training jobs, 157.9-158.8 us over 3 runs, 2026-12-24; the full
``benchmarks/env_step.py`` gave 162 us there, and 337 us on a Zen 3)."""
PROBE_STEPS = 200
PROBE_REPS = 3


def env_step_us(steps: int = PROBE_STEPS, reps: int = PROBE_REPS, seed: int = 0) -> float:
    """Mean over ``steps`` seeded uniform-random free-play steps of each step's fastest of ``reps`` runs (us)."""
    import numpy as np
    from gymnasium import spaces

    from lerobot_play.envs.playroom.env import PlayroomEnv

    env = PlayroomEnv(max_episode_steps=steps + 1, terminate_on_success=False, overview=False)
    box = env.action_space
    if not isinstance(box, spaces.Box):
        raise TypeError(f"PlayroomEnv.action_space: expected a Box, got {box!r}")
    actions = np.random.default_rng(seed).uniform(box.low, box.high, size=(steps, *box.shape))
    best = np.full(steps, np.inf)
    clock = time.perf_counter
    for _ in range(reps):
        env.reset(seed=seed)
        for i, action in enumerate(actions.astype(np.float32)):
            t0 = clock()
            env.step(action)
            best[i] = min(best[i], clock() - t0)
    env.close()
    return float(best.mean()) * 1e6


@functools.cache
def env_speed_factor() -> float:
    """This machine's env step time over the reference machine's (> 1: slower); measured once per process."""
    return env_step_us() / REFERENCE_ENV_STEP_US
