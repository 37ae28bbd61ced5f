"""Control steps per second of PlayroomEnv.step (free play, random actions) vs. the raw physics alone.

The raw baseline is ``mujoco.mj_step(model, data, nstep=16)`` on the same model and on exactly the same
states: an untimed pass records, before every env step, the full physics state and the actuator targets the
env computed; the raw pass restores each state (untimed), sets those targets and times one
``mj_step(nstep=16)``. Both sides therefore simulate the identical trajectory (same contacts, same solver
work) and the difference is the env's own cost (action checks, IK, observation, stability check). The raw
steps run with MuJoCo's stage timers off, as ``PlayroomPhysics.step`` does (:mod:`~lerobot_play.envs.
playroom.engine_timers`), so the timers' cost counts on neither side.
Every step is timed individually in several interleaved repetitions and the per-step minimum is kept,
which makes the numbers robust to other load on a shared 2-core machine.

The last line is ``env_overhead_ratio=<env step time / raw physics time>`` (target <= 1.15, issue 25; 1.29 on
the Zen 3 box under load, docs/playroom.md "Performance").

Usage: ``.venv/bin/python benchmarks/env_step.py [--steps=1000] [--reps=5] [--seed=0] [--task=NAME]``
"""

from __future__ import annotations

import argparse
import platform
import time

import mujoco
import numpy as np

from lerobot_play.envs.playroom.engine_timers import engine_timers_off
from lerobot_play.envs.playroom.env import PlayroomEnv


def _record(env: PlayroomEnv, actions: np.ndarray, seed: int) -> tuple[list[np.ndarray], np.ndarray]:
    env.reset(seed=seed)
    states, ctrls = [], np.empty((len(actions), env.physics.model.nu))
    for i, a in enumerate(actions):
        states.append(env.physics.get_state())
        _, _, terminated, truncated, info = env.step(a)
        if terminated or truncated:
            raise RuntimeError(f"episode ended at step {i} during the benchmark: {info['unstable_reason']!r}")
        ctrls[i] = env.physics.data.ctrl
    return states, ctrls


def _time_env(env: PlayroomEnv, actions: np.ndarray, seed: int) -> np.ndarray:
    env.reset(seed=seed)
    times = np.empty(len(actions))
    clock = time.perf_counter
    for i, a in enumerate(actions):
        t0 = clock()
        env.step(a)
        times[i] = clock() - t0
    return times


def _time_raw(env: PlayroomEnv, states: list[np.ndarray], ctrls: np.ndarray) -> np.ndarray:
    physics = env.physics
    model, data, nstep = physics.model, physics.data, physics.n_substeps
    timers_off = engine_timers_off()
    times = np.empty(len(states))
    clock = time.perf_counter
    for i, (state, ctrl) in enumerate(zip(states, ctrls, strict=True)):
        physics.set_state(state)
        data.ctrl[:] = ctrl
        with timers_off:
            t0 = clock()
            mujoco.mj_step(model, data, nstep)
            times[i] = clock() - t0
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000, help="control steps of the benchmark episode")
    parser.add_argument("--reps", type=int, default=5, help="interleaved repetitions (per-step minimum kept)")
    parser.add_argument("--seed", type=int, default=0, help="reset seed and action seed")
    parser.add_argument(
        "--task", default=None, help="a task name to include the predicate (default: free play)"
    )
    args = parser.parse_args()
    env = PlayroomEnv(task=args.task, max_episode_steps=args.steps + 1, terminate_on_success=False)
    rng = np.random.default_rng(args.seed)
    actions = rng.uniform(env.action_space.low, env.action_space.high, size=(args.steps, 8)).astype(
        np.float32
    )
    states, ctrls = _record(env, actions, args.seed)
    env_t, raw_t = np.full(args.steps, np.inf), np.full(args.steps, np.inf)
    for _ in range(args.reps):
        env_t = np.minimum(env_t, _time_env(env, actions, args.seed))
        raw_t = np.minimum(raw_t, _time_raw(env, states, ctrls))
    t_env, t_raw = float(env_t.mean()), float(raw_t.mean())
    m = env.physics.model
    print(
        f"machine: {platform.processor() or platform.machine()}, mujoco {mujoco.__version__}, numpy {np.__version__}"
    )
    print(
        f"model: nq={m.nq} nv={m.nv} ngeom={m.ngeom}, timestep {m.opt.timestep:.6f} s x {env.physics.n_substeps}"
    )
    mode = f"task {args.task}" if args.task else "free play"
    print(f"config: {mode}, uniform random actions, {args.steps} steps x {args.reps} reps, per-step min")
    print(f"env  PlayroomEnv.step : {t_env * 1e6:8.1f} us/step  {1.0 / t_env:8.0f} steps/s")
    print(f"raw  mj_step(nstep=16): {t_raw * 1e6:8.1f} us/step  {1.0 / t_raw:8.0f} steps/s")
    print(f"env overhead: {(t_env - t_raw) * 1e6:.1f} us/step")
    print(f"env_overhead_ratio={t_env / t_raw:.3f}")


if __name__ == "__main__":
    main()
