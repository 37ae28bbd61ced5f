"""Teacher forcing through the acting path: does the policy, fed the env's observations, agree with the solver?

``teacher_forced_fit.py`` checks the training forward pass on dataset windows. This checks what
``lerobot-eval`` runs: env observation -> preprocessor -> ``select_action`` (recurrent state kept across
calls, ``action_selection=mean``) -> postprocessor. For each of the 18 tasks and the first ``--instances``
held-out suite instances, the task's scripted solver acts from the instance's start for up to 240 steps
(until success), and at every step the policy is asked for its action on the same observation. The solver's
action is executed, so the policy sees the states of a successful run: no compounding error. Printed: per
task and overall, the correlation of the policy's action with the solver's for x / y / z and the fingers,
split into the first half and the second half of each run (the goal is further away early on), and the
goal the policy is given:

- ``env``: the instance's goal observation, as in ``lerobot-eval``;
- ``hindsight``: the state reached ``--hindsight`` steps later in this run (capped at its end), as in
  training.

High agreement with the ``hindsight`` goal and low with the ``env`` goal points at the goal horizon; low in
both at the acting path or the data.

    python experiments/diagnostics/env_forced_fit.py CHECKPOINT_DIR [--instances 2] [--hindsight 48]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import torch
from goal_progress import GOAL_TYPES
from suite_rollout import rollout

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.envs.playroom.solvers import make_solver
from lerobot_play.envs.playroom.suite import load_suite
from lerobot_play.envs.playroom.tasks import TASK_NAMES
from lerobot_play.rollout.actors import PolicyActor

DIMS = {"x": [0], "y": [1], "z": [2], "fingers": [7]}


def _solver_run(task: str, inst, seed: int) -> tuple[list[dict], np.ndarray, np.ndarray]:
    """The observations and actions of one solver run from the instance's start, and the env goal."""

    def make_step(obs: dict):
        solver = make_solver(task, rng=np.random.default_rng(seed))
        solver.reset(obs)
        return solver.act

    run = rollout(task, inst, make_step)
    return run.observations, run.actions, run.goal.astype(np.float32)


def _policy_actions(policy: PolicyActor, observations: list[dict], goals: np.ndarray) -> np.ndarray:
    policy.reset()
    out = [policy.act_observation(obs, goal) for obs, goal in zip(observations[:-1], goals, strict=True)]
    return np.asarray(out, dtype=np.float32)


def _corr(p: np.ndarray, y: np.ndarray) -> str:
    cells = []
    for idx in DIMS.values():
        a, b = p[:, idx].ravel(), y[:, idx].ravel()
        cells.append(f"{np.corrcoef(a, b)[0, 1]:+.2f}" if a.std() > 0 and b.std() > 0 else "  n/a")
    return " ".join(cells)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoint", type=Path)
    parser.add_argument("--instances", type=int, default=2)
    parser.add_argument("--hindsight", type=int, default=48)
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    policy = PolicyActor(args.checkpoint, types=GOAL_TYPES, action_selection="mean")
    if policy.policy.config.type == "lmp":
        policy.policy.config.plan_selection = "mean"
    suite = load_suite()
    header = " ".join(f"{d:>5s}" for d in DIMS)
    print(
        f"{'task':20s} {'steps':>5s} | env goal 1st half: {header} | 2nd half: {header} | hindsight: {header}"
    )
    pooled = {"env1": ([], []), "env2": ([], []), "hind": ([], [])}
    for task in TASK_NAMES:
        rows = {k: ([], []) for k in pooled}
        lengths = []
        for i, inst in enumerate(suite[task][: args.instances]):
            observations, actions, env_goal = _solver_run(task, inst, seed=i)
            n = len(actions)
            lengths.append(n)
            states = np.stack(
                [np.concatenate([o[F.ENV_KEY_STATE], o[F.ENV_KEY_ENV_STATE]]) for o in observations]
            )
            ahead = np.minimum(np.arange(n) + args.hindsight, n)
            p_env = _policy_actions(policy, observations, np.repeat(env_goal[None], n, axis=0))
            p_hind = _policy_actions(policy, observations, states[ahead].astype(np.float32))
            half = n // 2
            for key, p, y in (
                ("env1", p_env[:half], actions[:half]),
                ("env2", p_env[half:], actions[half:]),
                ("hind", p_hind, actions),
            ):
                rows[key][0].append(p)
                rows[key][1].append(y)
        cells = []
        for key in pooled:
            p, y = np.concatenate(rows[key][0]), np.concatenate(rows[key][1])
            pooled[key][0].append(p)
            pooled[key][1].append(y)
            cells.append(_corr(p, y))
        print(
            f"{task:20s} {int(np.mean(lengths)):5d} | {cells[0]:>36s} | {cells[1]:>23s} | {cells[2]:>23s}",
            flush=True,
        )
    cells = [_corr(np.concatenate(p), np.concatenate(y)) for p, y in pooled.values()]
    print(f"{'all':20s} {'':5s} | {cells[0]:>36s} | {cells[1]:>23s} | {cells[2]:>23s}")


if __name__ == "__main__":
    main()
