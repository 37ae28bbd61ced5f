"""Success rate and duration of every behaviour of the scripted operator over one continuous trace.

Runs the play operator for STEPS control steps from one seeded scene (:mod:`drive`: no recorder, no
episode cuts) and prints, per behaviour: the number of runs, the share that succeeded (a task attempt: it
fired a task predicate; ``stand_up``: the block ended upright; free behaviours: 0), the mean duration, and
how many ended at their step budget. The task rows are the per-task attempt table of the operator traces.

    python experiments/operator/attempts.py FREE_PLAY_WEIGHT STEPS
"""

import sys
from collections import defaultdict

from drive import drive

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.datasets.human_play import stream_seed
from lerobot_play.operators.play_operator import BehaviourEnd, PlayOperator


def main() -> None:
    free_play_weight, steps = float(sys.argv[1]), int(sys.argv[2])
    stats = defaultdict(lambda: [0, 0, 0, 0])  # attempts, successes, steps, ended at the budget

    def count(end: BehaviourEnd) -> None:
        row = stats[end.name]
        row[0] += 1
        if end.is_task:
            row[1] += bool(end.achieved)
        elif end.name == "stand_up":
            row[1] += bool(end.scene.block_long_axis_up() > 0.7)
        row[2] += end.steps
        row[3] += end.at_budget

    op = PlayOperator(seed=stream_seed(0, 0), free_play_weight=free_play_weight, on_behaviour_end=count)
    drive(op, steps)
    for name, (n, ok, took, capped) in sorted(stats.items()):
        print(f"{name:20s} n={n:3d} succ={ok / n:.2f} {took / n / F.FPS:.1f}s at_budget={capped}")
    n, ok, took, capped = (sum(row[i] for row in stats.values()) for i in range(4))
    print(f"all {n} succ {ok} {took / n / F.FPS:.1f}s at_budget {capped}")


if __name__ == "__main__":
    main()
