"""SHA-256 of everything PlayroomEnv.step produces, to check that a speed-up leaves trajectories bit-identical.

Run it under two checkouts (``PYTHONPATH=CHECKOUT``) and compare the printed digests:

- ``env``: every step's observation, reward, flags, info, qpos, qvel, ctrl, warm start, userdata and time
  over free play with uniform random float32 actions, out-of-bound float64 actions (clipped), Python-list
  actions, translation-only actions and a constant push to the stops (the joint-limit re-solve), then 150
  random steps of each of the 18 tasks (every third with the end-effector perturbation, every second with a
  neutral reset);
- ``record``: the frames ``record_play`` would write (state, environment state, action, behaviour labels)
  for ``--frames`` frames of scripted operator play, without and with DART execution noise.

Usage: ``PYTHONPATH=. .venv/bin/python experiments/env_step_exactness/trajectory_hash.py [--steps=600]
[--frames=9000]``
"""

from __future__ import annotations

import argparse
import hashlib

import numpy as np

from lerobot_play.datasets.human_play import make_play_env, record_play
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.tasks import TASK_NAMES


def _feed(h, env: PlayroomEnv, obs: dict, reward=0.0, terminated=False, truncated=False, info=None) -> None:
    for key in sorted(obs):
        h.update(key.encode() + str(obs[key].dtype).encode() + np.ascontiguousarray(obs[key]).tobytes())
    flags = (
        reward,
        terminated,
        truncated,
        info["is_success"],
        info["physics_unstable"],
        info["unstable_reason"],
    )
    h.update(repr(flags).encode() + info["lights"].tobytes() + info["ee_offset"].tobytes())
    d = env.physics.data
    for a in (d.qpos, d.qvel, d.ctrl, d.qacc_warmstart, d.userdata, np.float64(d.time)):
        h.update(a.tobytes())


def _run(h, env: PlayroomEnv, seed: int, actions) -> None:
    obs, info = env.reset(seed=seed)
    _feed(h, env, obs, info=info)
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        _feed(h, env, obs, reward, terminated, truncated, info)
        if terminated or truncated:
            obs, info = env.reset(seed=seed + 1000)
            _feed(h, env, obs, info=info)


def env_digest(steps: int) -> str:
    h, rng = hashlib.sha256(), np.random.default_rng(0)
    env = PlayroomEnv(max_episode_steps=steps + 1, terminate_on_success=False)
    lo, hi = env.action_space.low, env.action_space.high
    _run(h, env, 0, rng.uniform(lo, hi, size=(steps, 8)).astype(np.float32))
    _run(h, env, 1, rng.uniform(lo, hi, size=(steps, 8)) * 3)  # float64, out of bounds
    _run(h, env, 2, [a.tolist() for a in rng.uniform(lo, hi, size=(50, 8))])
    translate = np.zeros((steps, 8), np.float32)
    translate[:, :3] = rng.uniform(lo[:3], hi[:3], size=(steps, 3))
    _run(h, env, 3, translate)
    push = np.tile(hi, (steps, 1))
    push[:, 6:] = lo[6:]
    _run(h, env, 4, push)
    for i, task in enumerate(TASK_NAMES):
        perturb, arm = (0.1 if i % 3 == 0 else 0.0), ("neutral" if i % 2 else "start")
        env = PlayroomEnv(task=task, max_episode_steps=120, ee_perturbation_m=perturb, reset_mode=arm)
        _run(h, env, 10 + i, rng.uniform(lo, hi, size=(150, 8)).astype(np.float32))
    return h.hexdigest()


class _HashWriter:
    """The writer interface record_play uses, hashing what it would store."""

    camera_names: tuple[str, ...] = ()

    def __init__(self) -> None:
        self.num_episodes, self.h = 0, hashlib.sha256()

    def start_episode(self, seed: int, source: str | None = None) -> None:
        self.h.update(repr(seed).encode())

    def add_frame(self, state, environment_state, action, images=None, **labels) -> None:
        for x in (state, environment_state, action):
            self.h.update(np.ascontiguousarray(x).tobytes())
        self.h.update(repr(sorted(labels.items())).encode())

    def discard_episode(self) -> None:
        self.h.update(b"discard")

    def save_episode(self) -> int:
        self.num_episodes += 1
        self.h.update(b"save")
        return self.num_episodes


def record_digest(frames: int, noise: float) -> str:
    writer = _HashWriter()
    record_play(writer, frames, 1800, seed=0, env=make_play_env(), execution_noise=noise)
    return writer.h.hexdigest()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=600, help="steps of each free-play sequence")
    parser.add_argument("--frames", type=int, default=9000, help="frames of each recording (0 = skip)")
    args = parser.parse_args()
    print(f"env {env_digest(args.steps)}")
    if args.frames:
        for noise in (0.0, 0.004):
            print(f"record noise={noise} {record_digest(args.frames, noise)}")


if __name__ == "__main__":
    main()
