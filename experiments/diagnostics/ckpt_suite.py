"""Roll a gcbc/lmp checkpoint out on the suite with ``suite_rollout`` (not ``lerobot-eval``): the check that
both give the same success count.

    python experiments/diagnostics/ckpt_suite.py CHECKPOINT_DIR [sample|mode|mean]
"""

import sys

import torch
from goal_progress import GOAL_TYPES
from suite_rollout import rollout

from lerobot_play.envs.playroom.suite import load_suite
from lerobot_play.envs.playroom.tasks import TASK_NAMES
from lerobot_play.rollout.actors import PolicyActor

INSTANCES = 5


def main() -> None:
    torch.set_num_threads(1)
    torch.manual_seed(0)
    overrides = {"action_selection": sys.argv[2]} if len(sys.argv) > 2 else {}
    policy = PolicyActor(sys.argv[1], types=GOAL_TYPES, **overrides)
    suite, total = load_suite(), 0

    def make(obs):
        policy.reset()
        return policy.act_observation

    for task in TASK_NAMES:
        wins = sum(rollout(task, inst, make).success_at is not None for inst in suite[task][:INSTANCES])
        total += wins
        print(task, wins, flush=True)
    print(f"success={total}/{len(TASK_NAMES) * INSTANCES}")


if __name__ == "__main__":
    main()
