"""Where the scripted operator's control steps go: share of steps, starts and mean duration per behaviour.

python experiments/operator/op_time.py [FREE_PLAY_WEIGHT]   (10 simulated minutes, operator stream seed 0)
"""

import collections
import sys

from drive import drive

from lerobot_play.datasets.human_play import stream_seed
from lerobot_play.operators.play_operator import PlayOperator

STEPS = 18000
"""10 minutes at 30 Hz."""

free_play_weight = float(sys.argv[1]) if len(sys.argv) > 1 else 1.0
op = PlayOperator(seed=stream_seed(0, 0), free_play_weight=free_play_weight)
steps = collections.Counter()


def count(i: int) -> None:
    steps[op.behaviour] += 1


drive(op, STEPS, after_act=count)
total = sum(steps.values())
for name, n in steps.most_common():
    starts = op.started[name]
    print(f"{name:22s} {100 * n / total:5.1f}% steps, {starts} starts, {n / max(starts, 1) / 30:.1f} s each")
