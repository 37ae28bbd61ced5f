"""Where a Playroom physics step goes, and what MuJoCo's solver options would save (issue #3's recording speed).

An untimed pass records, under the scripted play operator (manipulation, contacts), the physics state and
actuator targets before every 30 Hz control step. Then, on exactly those states:

1. ``baseline``: ``mj_step(nstep=16)`` with the shipped options (Newton, elliptic cones, implicitfast);
2. the per-substep cost of each stage of ``mj_step`` (``mj_fwdPosition`` incl. collision, ``mj_collision``
   alone, ``mj_fwdVelocity``, ``mj_fwdActuation``, ``mj_fwdAcceleration``, ``mj_fwdConstraint``,
   ``mj_implicit``), and the mean number of contacts and solver iterations;
3. each option variant (one ``mjOption`` field changed on a fresh copy of the model), timed the same way,
   with the largest joint-position difference from the baseline after one control step (0 = same physics);
4. MuJoCo's stage timers off (:mod:`lerobot_play.envs.playroom.engine_timers`, what ``PlayroomPhysics.step``
   does), timed on and off in turn on every recorded state so that drift cancels;
5. MuJoCo's sleeping islands (``mjENBL_SLEEP``, default ``sleep_tolerance``): bodies at rest stop being
   simulated until something touches them. Sleep is a state that builds up over time, so this one is
   timed on a continuous run of operator play with sleep off and on (same seed; the runs diverge once a
   body falls asleep), with the mean number of awake kinematic trees and the largest environment-state
   difference after 100 and 1,000 steps.

Prints us per control step for each, and ``speedup=<baseline / variant>``. The last line is
``best_exact_speedup=<largest speed-up among variants whose qpos differs by < 1e-9>``.

Usage: ``.venv/bin/python benchmarks/physics_options.py [--frames=1800] [--seed=0]``
"""

from __future__ import annotations

import argparse
import contextlib
import platform
import time

import mujoco
import numpy as np

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.datasets.human_play import make_play_env, stream_seed
from lerobot_play.envs.playroom.engine_timers import engine_timers_off
from lerobot_play.envs.playroom.layout import N_SUBSTEPS
from lerobot_play.envs.playroom.physics import SCENE_XML
from lerobot_play.operators.play_operator import PlayOperator

SPEC = mujoco.mjtState.mjSTATE_INTEGRATION
VARIANTS = {
    "tolerance=1e-6": ("tolerance", 1e-6),
    "iterations=10": ("iterations", 10),
    "ls_iterations=5": ("ls_iterations", 5),
    "cone=pyramidal": ("cone", mujoco.mjtCone.mjCONE_PYRAMIDAL),
    "solver=CG": ("solver", mujoco.mjtSolver.mjSOL_CG),
    "integrator=Euler": ("integrator", mujoco.mjtIntegrator.mjINT_EULER),
    "jacobian=sparse": ("jacobian", mujoco.mjtJacobian.mjJAC_SPARSE),
    "jacobian=dense": ("jacobian", mujoco.mjtJacobian.mjJAC_DENSE),
}
STAGES = {
    "fwdPosition (incl. collision)": mujoco.mj_fwdPosition,
    "fwdVelocity": mujoco.mj_fwdVelocity,
    "fwdActuation": mujoco.mj_fwdActuation,
    "fwdAcceleration": mujoco.mj_fwdAcceleration,
    "fwdConstraint": mujoco.mj_fwdConstraint,
    "implicit": mujoco.mj_implicit,
}


def start_play(seed: int, sleep: bool = False):
    """A free-play env (with MuJoCo's sleeping islands if ``sleep``), the operator of stream ``seed`` and the
    first observation, reset as ``record_play`` resets its first episode."""
    env = make_play_env()
    if sleep:
        env.unwrapped.physics.model.opt.enableflags |= int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    op = PlayOperator(seed=stream_seed(seed, 0))
    obs, _ = env.reset(seed=int(np.random.default_rng(stream_seed(seed, 0)).integers(2**31)))
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    return env, op, obs


def record_states(frames: int, seed: int) -> tuple[np.ndarray, np.ndarray, float, float]:
    """(frames, state) and (frames, nu) before each control step of operator play; mean ncon, solver iters."""
    env, op, obs = start_play(seed)
    physics = env.unwrapped.physics
    model, data = physics.model, physics.data
    states = np.empty((frames, mujoco.mj_stateSize(model, SPEC)))
    ctrls = np.empty((frames, model.nu))
    ncon, niter = [], []
    for i in range(frames):
        action = op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
        mujoco.mj_getState(model, data, states[i], SPEC)
        obs, _, terminated, _, _ = env.step(action)
        ctrls[i] = data.ctrl  # the targets the env computed for this step
        ncon.append(data.ncon)
        niter.append(int(data.solver_niter[0]))
        if terminated:
            raise RuntimeError(f"play ended at frame {i} during the benchmark")
    env.close()
    return states, ctrls, float(np.mean(ncon)), float(np.mean(niter))


def time_steps(
    model, data, states: np.ndarray, ctrls: np.ndarray, n_substeps: int
) -> tuple[float, np.ndarray]:
    """Mean us per control step over the recorded states, and the qpos after each step."""
    total, qpos = 0.0, np.empty((len(states), model.nq))
    for i, (state, ctrl) in enumerate(zip(states, ctrls, strict=True)):
        mujoco.mj_setState(model, data, state, SPEC)
        data.ctrl[:] = ctrl
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, n_substeps)
        total += time.perf_counter() - t0
        qpos[i] = data.qpos
    return total / len(states) * 1e6, qpos


def time_timers(
    model, data, states: np.ndarray, ctrls: np.ndarray, n_substeps: int
) -> tuple[float, float, float]:
    """Mean us per control step with MuJoCo's stage timers on and off, the two timed in turn on each recorded
    state, and the largest qpos difference between them (0 = the same physics)."""
    totals, diff, qpos_on = [0.0, 0.0], 0.0, np.empty(model.nq)
    for state, ctrl in zip(states, ctrls, strict=True):
        for off in (False, True):
            mujoco.mj_setState(model, data, state, SPEC)
            data.ctrl[:] = ctrl
            with engine_timers_off() if off else contextlib.nullcontext():
                t0 = time.perf_counter()
                mujoco.mj_step(model, data, n_substeps)
                totals[off] += time.perf_counter() - t0
            if off:
                diff = max(diff, float(np.abs(data.qpos - qpos_on).max()))
            else:
                qpos_on[:] = data.qpos
    on_us, off_us = (t / len(states) * 1e6 for t in totals)
    return on_us, off_us, diff


def time_stages(model, data, states: np.ndarray, ctrls: np.ndarray, n_substeps: int) -> dict[str, float]:
    """Mean us per substep of each stage of mj_step (implicitfast), running the 16 substeps of every 4th
    recorded control step stage by stage, and of mj_collision alone at those control steps."""
    totals = dict.fromkeys([*STAGES, "  of which collision"], 0.0)
    count = 0
    for state, ctrl in zip(states[::4], ctrls[::4], strict=True):
        mujoco.mj_setState(model, data, state, SPEC)
        data.ctrl[:] = ctrl
        for _ in range(n_substeps):  # the stages in order are one implicitfast substep
            for name, stage in STAGES.items():
                t0 = time.perf_counter()
                stage(model, data)
                totals[name] += time.perf_counter() - t0
            count += 1
    for state in states[::4]:  # collision alone, on its own pass: it resets the arena that the stages use
        mujoco.mj_setState(model, data, state, SPEC)
        mujoco.mj_kinematics(model, data)
        t0 = time.perf_counter()
        mujoco.mj_collision(model, data)
        totals["  of which collision"] += (time.perf_counter() - t0) * n_substeps
    return {name: t / count * 1e6 for name, t in totals.items()}


def play_run(frames: int, seed: int, sleep: bool) -> tuple[float, float, float, np.ndarray]:
    """A continuous run of operator play: us per control step in ``mj_step`` and in all (operator + env),
    the mean number of awake trees, and the (frames, 11) environment states."""
    env, op, obs = start_play(seed, sleep)
    physics = env.unwrapped.physics
    step, spent = physics.step, [0.0]

    def timed_step() -> None:
        t0 = time.perf_counter()
        step()
        spent[0] += time.perf_counter() - t0

    physics.step = timed_step
    env_states, awake = np.empty((frames, F.ENV_DIM)), 0
    t0 = time.perf_counter()
    for i in range(frames):
        obs, _, terminated, _, _ = env.step(op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE]))
        env_states[i] = obs[F.ENV_KEY_ENV_STATE]
        awake += physics.data.ntree_awake
        if terminated:
            raise RuntimeError(f"play ended at frame {i} during the benchmark (sleep={sleep})")
    total = time.perf_counter() - t0
    env.close()
    return spent[0] / frames * 1e6, total / frames * 1e6, awake / frames, env_states


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=1800)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, mujoco {mujoco.__version__}")
    states, ctrls, ncon, niter = record_states(args.frames, args.seed)
    model = mujoco.MjModel.from_xml_path(str(SCENE_XML))
    data = mujoco.MjData(model)
    n_substeps = N_SUBSTEPS
    print(
        f"{args.frames} control steps of operator play, {n_substeps} substeps each, "
        f"mean contacts {ncon:.2f}, mean Newton iterations {niter:.2f}"
    )
    base_us, base_q = time_steps(model, data, states, ctrls, n_substeps)
    print(f"baseline: {base_us:.1f} us per control step (mj_step x {n_substeps})")
    for name, us in time_stages(model, data, states, ctrls, n_substeps).items():
        print(f"  {name:32s} {us:6.2f} us per substep")
    best_exact = 1.0
    for name, (field, value) in VARIANTS.items():
        variant = mujoco.MjModel.from_xml_path(str(SCENE_XML))
        setattr(variant.opt, field, value)
        us, qpos = time_steps(variant, mujoco.MjData(variant), states, ctrls, n_substeps)
        diff = float(np.abs(qpos - base_q).max())
        speedup = base_us / us
        if diff < 1e-9:
            best_exact = max(best_exact, speedup)
        print(f"{name:18s} {us:7.1f} us  speedup={speedup:.2f}  max|dqpos|={diff:.1e}")
    on_us, off_us, diff = time_timers(model, data, states, ctrls, n_substeps)
    if diff < 1e-9:
        best_exact = max(best_exact, on_us / off_us)
    print(
        f"engine timers off  {off_us:7.1f} us  speedup={on_us / off_us:.2f}  max|dqpos|={diff:.1e}"
        f"  (timers on, in turn: {on_us:.1f} us)"
    )
    (off_us, off_all, off_awake, off_env), (on_us, on_all, on_awake, on_env) = (
        play_run(args.frames, args.seed, sleep) for sleep in (False, True)
    )
    gaps = [float(np.abs(on_env[i] - off_env[i]).max()) for i in (99, min(999, args.frames - 1))]
    print(
        f"continuous play, sleep off: {off_us:.1f} us in mj_step, {off_all:.1f} us per control step in all, "
        f"{off_awake:.2f} trees awake of {model.ntree}"
    )
    print(
        f"continuous play, sleep on:  {on_us:.1f} us in mj_step, {on_all:.1f} us per control step in all, "
        f"{on_awake:.2f} trees awake; max|d env state| after 100 / 1,000 steps {gaps[0]:.1e} / {gaps[1]:.1e}"
    )
    print(f"sleep_physics_speedup={off_us / on_us:.2f}  sleep_step_speedup={off_all / on_all:.2f}")
    print(f"best_exact_speedup={best_exact:.2f}")


if __name__ == "__main__":
    main()
