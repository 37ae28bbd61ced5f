"""Benchmark: the Playroom's physics step under different MuJoCo versions (why ``mujoco`` is pinned to 4.1.0).

An untimed pass records, under the scripted play operator, the full integration state at the start and the
actuator targets of every 30 Hz control step. Each interpreter given (this one first, then every
``--python``, e.g. a virtualenv with another ``mujoco``) then replays those targets open loop on the shipped
scene, ``mj_step(nstep=16)`` per control step, ``--repeats`` times, in a subprocess pinned to one core.

Prints, per interpreter, its MuJoCo version, the best time per control step, and a hash of the replayed
joint positions (equal hashes = the same physics, bit for bit), then ``speedup=<first / this>``. The last
line is ``speedup=`` of the last interpreter.

Usage::

    .venv/bin/python benchmarks/mujoco_versions.py [--frames=3000] [--repeats=3] [--python=/other/venv/bin/python ...]

Make another version's interpreter with, e.g., ``python3.12 -m venv /tmp/mj401 && /tmp/mj401/bin/pip install
mujoco==4.0.1 numpy==<this numpy>``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import mujoco
import numpy as np
from physics_options import start_play  # the benchmark beside this one (same operator start)

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.envs.playroom.physics import SCENE_XML

SPEC = "mjSTATE_INTEGRATION"

# runs in the other interpreter: only mujoco and numpy there
REPLAY = """
import hashlib, sys, time
import mujoco, numpy as np
xml, trace, repeats, spec = sys.argv[1], sys.argv[2], int(sys.argv[3]), getattr(mujoco.mjtState, sys.argv[4])
m = mujoco.MjModel.from_xml_path(xml)
d = mujoco.MjData(m)
t = np.load(trace)
best, digest = float("inf"), ""
for _ in range(repeats):
    mujoco.mj_setState(m, d, t["state"], spec)
    h = hashlib.sha256()
    t0 = time.perf_counter()
    for ctrl in t["ctrl"]:
        d.ctrl[:] = ctrl
        mujoco.mj_step(m, d, 16)
        h.update(d.qpos.tobytes())
    best = min(best, time.perf_counter() - t0)
    digest = h.hexdigest()[:16]
print(mujoco.__version__, best / len(t["ctrl"]) * 1e6, digest)
"""


def record_trace(path: Path, frames: int, seed: int) -> None:
    """The start state and per-step actuator targets of ``frames`` steps of operator play."""
    env, op, obs = start_play(seed)
    physics = env.unwrapped.physics
    spec = getattr(mujoco.mjtState, SPEC)
    state = np.empty(mujoco.mj_stateSize(physics.model, spec))
    mujoco.mj_getState(physics.model, physics.data, state, spec)
    ctrl = []
    for _ in range(frames):
        obs, _, terminated, _, _ = env.step(op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE]))
        ctrl.append(physics.data.ctrl.copy())
        if terminated:
            break
    np.savez(path, state=state, ctrl=np.array(ctrl))


def replay(python: str, trace: Path, repeats: int) -> tuple[str, float, str]:
    cmd = [python, "-c", REPLAY, str(SCENE_XML), str(trace), str(repeats), SPEC]
    if hasattr(os, "sched_getaffinity"):
        cmd = ["taskset", "-c", str(min(os.sched_getaffinity(0))), *cmd]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.split()
    return out[0], float(out[1]), out[2]


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--python", action="append", default=[], help="another interpreter (repeatable)")
    args = parser.parse_args(argv)
    if args.frames < 1 or args.repeats < 1:
        parser.error(f"--frames={args.frames} and --repeats={args.repeats}: expected >= 1")
    with tempfile.TemporaryDirectory() as tmp:
        trace = Path(tmp) / "trace.npz"
        record_trace(trace, args.frames, args.seed)
        print(f"trace: {len(np.load(trace)['ctrl'])} control steps of operator play (seed {args.seed})")
        first = None
        for python in [sys.executable, *args.python]:
            version, us, digest = replay(python, trace, args.repeats)
            first = first if first is not None else us
            print(f"mujoco {version:8s} {us:8.1f} us per control step  qpos hash {digest}  ({python})")
            print(f"speedup={first / us:.3f}")


if __name__ == "__main__":
    main()
