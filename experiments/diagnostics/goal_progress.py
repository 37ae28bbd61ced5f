"""Closed-loop goal progress of a goal-conditioned checkpoint (lmp, gcbc), next to random and still actions.

Success is all-or-nothing; this shows whether a policy moves the scene *towards* its goal at all. For each
of the 18 tasks and the first ``--instances`` held-out suite instances, it rolls the policy out for 240 steps
(instance start, goal observation, as ``lerobot-eval``), and also random actions (uniform in the action
box, seeded), zero actions and the task's scripted solver (the check that the measure sees success: the
solver's run is not the one the instance was made with, so it may still fail now and then). The gap is the distance between the scene's 11-D environment state and the
goal's, in units of the training set's std per dimension, over the dimensions the task changes (where
start and goal differ by more than 0.1 std). Printed per task and on average: the share of the start gap
closed at the best step of the episode, ``1 - min_t gap_t / gap_0``; the same for the end-effector's
distance (m) to the goal's end-effector position (the full 19-D goal includes where the arm ends); and the
success count.

    python experiments/diagnostics/goal_progress.py CHECKPOINT_DIR [--instances 2]
"""

from __future__ import annotations

import argparse
from functools import partial
from pathlib import Path

import numpy as np
import torch
from safetensors.torch import load_file
from suite_rollout import rollout

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.envs.playroom.solvers import make_solver
from lerobot_play.envs.playroom.suite import load_suite
from lerobot_play.envs.playroom.tasks import TASK_NAMES
from lerobot_play.rollout.actors import PolicyActor

MOVED_STD = 0.1
GOAL_TYPES = ("lmp", "gcbc")
"""The goal-conditioned policy types."""


def _env_std(checkpoint: Path) -> np.ndarray:
    """The training set's std of the environment state, as saved with the preprocessor's normalizer."""
    for path in checkpoint.glob("policy_preprocessor_step_*_normalizer_processor.safetensors"):
        stats = load_file(path)
        return stats[f"{F.OBS_ENV_STATE}.std"].numpy()
    raise FileNotFoundError(f"no normalizer stats in {checkpoint}")


def progress(run, std: np.ndarray) -> tuple[float | None, float]:
    """(scene gap closed, arm gap closed) of one rollout at its best step; the scene gap is None when the
    task's goal moves no environment dimension by more than ``MOVED_STD`` of ``std``."""
    states, goal = run.states(), run.goal
    start, states = states[0], states[1:]
    ee = np.linalg.norm(states[:, :3] - goal[:3], axis=1)  # (T,) m
    arm = 1.0 - ee.min() / np.linalg.norm(start[:3] - goal[:3])
    scene, scene_goal, scene_start = states[:, F.STATE_DIM :], goal[F.STATE_DIM :], start[F.STATE_DIM :]
    moved = np.abs(scene_goal - scene_start) / std > MOVED_STD
    if not moved.any():
        return None, float(arm)
    gap0 = np.linalg.norm(((scene_goal - scene_start) / std)[moved])
    gaps = np.linalg.norm(((scene - scene_goal) / std)[:, moved], axis=1)
    return float(1.0 - gaps.min() / gap0), float(arm)


def random_actor(task: str, seed: int, obs: dict):
    """Uniform actions in the action box, seeded by ``seed`` (the instance index)."""
    rng = np.random.default_rng(seed)
    return lambda obs: rng.uniform(F.ACTION_LOW, F.ACTION_HIGH).astype(np.float32)


def still_actor(task: str, seed: int, obs: dict):
    """Zero actions: the arm holds still."""
    return lambda obs: np.zeros(F.ACTION_DIM, np.float32)


def policy_actor(actor: PolicyActor):
    """The actor factory of a loaded goal policy: reset per rollout, then ``lerobot-eval``'s step."""

    def make(task: str, seed: int, obs: dict):
        actor.reset()
        return actor.act_observation

    return make


def task_progress(task: str, instances, actor, std: np.ndarray) -> tuple[list[float], list[float], int]:
    """(scene gaps closed, arm gaps closed, successes) of ``actor`` over ``instances`` of ``task``; tasks
    whose goal moves no environment dimension contribute no scene value."""
    scene, arm, wins = [], [], 0
    for i, inst in enumerate(instances):
        run = rollout(task, inst, partial(actor, task, i))
        scene_closed, arm_closed = progress(run, std)
        arm.append(arm_closed)
        wins += run.success_at is not None
        if scene_closed is not None:
            scene.append(scene_closed)
    return scene, arm, wins


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoint", type=Path)
    parser.add_argument("--instances", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    policy = PolicyActor(args.checkpoint, types=GOAL_TYPES)
    std = _env_std(args.checkpoint).astype(np.float64)
    suite = load_suite()

    def solver_actor(task, seed, obs):
        solver = make_solver(task, rng=np.random.default_rng(seed))
        solver.reset(obs)
        return solver.act

    actors = {
        "policy": policy_actor(policy),
        "scripted solver": solver_actor,
        "random": random_actor,
        "still": still_actor,
    }
    totals = {name: [] for name in actors}
    print(
        f"{'task':20s} "
        + " ".join(f"{name:>18s}" for name in actors)
        + "   (scene gap, arm gap closed; wins)"
    )
    for task in TASK_NAMES:
        row = []
        for name, act in actors.items():
            closed, reach, wins = task_progress(task, suite[task][: args.instances], act, std)
            totals[name].append((np.mean(closed), np.mean(reach)))
            row.append(f"{np.mean(closed):+5.2f} {np.mean(reach):+5.2f} {wins}/{len(reach)}".rjust(18))
        print(f"{task:20s} " + " ".join(row), flush=True)
    means = [np.mean(np.asarray(v), axis=0) for v in totals.values()]
    print(f"{'mean':20s} " + " ".join(f"{m[0]:+5.2f} {m[1]:+5.2f}".rjust(18) for m in means))


if __name__ == "__main__":
    main()
