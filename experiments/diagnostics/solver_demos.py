"""Record scripted-solver demonstrations of the 18 tasks as a play dataset (a sanity check of the learners).

Each episode starts at a task's start distribution (``env.reset(seed=s)``, seeds 300000 + 1000 * task
index + k: disjoint from the shipped suite's 100000+ and the tests' 0-99), runs the task's solver
(parameters from ``np.random.default_rng(s)``) and ends at the first step at which the task predicate
holds; runs that fail within 240 steps are dropped. The data is task-directed and clean, unlike play: a
goal-conditioned learner that cannot imitate it will not learn from play either. Goals for GCBC/LMP come
from hindsight relabelling as usual (the last state of each training window).

``--position_noise=STD`` records DART-style demonstrations (Laskey et al. 2017): the executed position
action gets i.i.d. Gaussian noise of STD m/step (seeded by the episode seed), the recorded action is the
solver's own, and after each step the solver's target mirror is set to the controller's true position
target, so the solver corrects the perturbation it sees. The data then shows recoveries from states just
off the solver's path, which clean demonstrations never visit.

    python experiments/diagnostics/solver_demos.py OUTPUT_DIR --per_task 30 [--position_noise 0.004]
"""

from __future__ import annotations

import argparse

import numpy as np
from tqdm import tqdm

from lerobot_play.datasets import features as F
from lerobot_play.datasets.writer import PlayDatasetWriter
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.solvers import make_solver
from lerobot_play.envs.playroom.tasks import TASK_NAMES

BASE_SEED = 300_000
STRIDE = 1_000
MAX_STEPS = 240


def record_demo(
    env: PlayroomEnv, writer: PlayDatasetWriter, task: str, seed: int, position_noise: float = 0.0
) -> bool:
    """One solver run from ``env.reset(seed=seed)``; committed if the task succeeds, else discarded."""
    obs, _ = env.reset(seed=seed)
    solver = make_solver(task, rng=np.random.default_rng(seed))
    solver.reset(obs)
    noise_rng = np.random.default_rng([seed, 1])
    writer.start_episode(seed=seed)
    for _ in range(MAX_STEPS):
        action = solver.act(obs)
        writer.add_frame(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE], action)
        executed = action
        if position_noise > 0:
            executed = action.copy()
            executed[:3] += noise_rng.normal(0.0, position_noise, 3).astype(np.float32)
        obs, _, terminated, _, info = env.step(executed)
        if position_noise > 0:
            solver.mover.target = env.controller.target_pos.copy()
        if terminated:
            break
        if info["is_success"]:
            writer.save_episode()
            return True
    writer.discard_episode()
    return False


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output_dir")
    parser.add_argument("--per_task", type=int, default=30)
    parser.add_argument("--position_noise", type=float, default=0.0)
    args = parser.parse_args()
    if args.position_noise < 0:
        parser.error(f"--position_noise: expected a std >= 0 (m/step), got {args.position_noise}")
    counts = {}
    with (
        PlayDatasetWriter(args.output_dir, "local/solver_demos", producer="solver_demos") as writer,
        tqdm(total=args.per_task * len(TASK_NAMES), unit="demo") as bar,
    ):
        for index, task in enumerate(TASK_NAMES):
            env = PlayroomEnv(
                task=task, obs_type="state", max_episode_steps=10**6, terminate_on_success=False
            )
            ok = 0
            for k in range(3 * args.per_task):
                if ok == args.per_task:
                    break
                ok += record_demo(env, writer, task, BASE_SEED + index * STRIDE + k, args.position_noise)
            bar.update(ok)
            counts[task] = ok
            env.close()
        print(
            f"{args.output_dir}: {writer.num_episodes} demos, {writer.num_frames} frames; per task {counts}"
        )


if __name__ == "__main__":
    main()
