"""A goal-conditioned checkpoint's closed-loop rollout next to the scripted solver's, every 12 steps.

One held-out suite instance (default 0) of one task, instance start, 240 steps, the checkpoint's own action
selection (sampling by default), torch seed 0. Printed for each: the goal, then every 12 steps the 19-D
state (robot 8, environment 11) and the 8-D action, and the step of success if any.

    python experiments/diagnostics/trace_rollout.py CHECKPOINT_DIR TASK [--instance 0]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import torch
from goal_progress import GOAL_TYPES
from suite_rollout import STEPS, rollout

from lerobot_play.envs.playroom.solvers import make_solver
from lerobot_play.envs.playroom.suite import load_suite
from lerobot_play.rollout.actors import PolicyActor

EVERY = 12


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoint", type=Path)
    parser.add_argument("task")
    parser.add_argument("--instance", type=int, default=0)
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    policy = PolicyActor(args.checkpoint, types=GOAL_TYPES)
    instance = load_suite()[args.task][args.instance]
    np.set_printoptions(precision=3, suppress=True, linewidth=200)

    def solver_actor(obs):
        solver = make_solver(args.task, rng=np.random.default_rng(0))
        solver.reset(obs)
        return solver.act

    def policy_actor(obs):
        policy.reset()
        return policy.act_observation

    for name, actor in (("solver", solver_actor), ("policy", policy_actor)):
        run = rollout(args.task, instance, actor)
        print(f"{name} goal {run.goal}")
        states = run.states()
        for t in range(0, len(run.actions), EVERY):
            print(f"{t:3d} s {states[t]} | a {run.actions[t]}")
        print(
            f"{name}: "
            + (
                f"SUCCESS at step {run.success_at}"
                if run.success_at is not None
                else f"no success in {STEPS}"
            )
        )


if __name__ == "__main__":
    main()
