"""How far the Mover's planning yaw had drifted from its orientation target at each behaviour start.

Runs the play operator for STEPS control steps from the seeded scene of :mod:`drive` and
records, at every behaviour start, the offset that ``Mover.resync_yaw`` removes (operator v5). Without the
resync (v4) each offset stayed until the next scene reset, and every later turn stopped that far off its
goal. Prints the count of starts, how many had an offset above 0.05 and 0.2 rad, the largest, and the
behaviours whose runs left the largest offsets behind.

    python experiments/operator/yaw_offsets.py STEPS
"""

import sys
from collections import Counter

import numpy as np
from drive import drive

from lerobot_play.datasets.human_play import stream_seed
from lerobot_play.operators.play_operator import PlayOperator


def main() -> None:
    steps = int(sys.argv[1])
    op = PlayOperator(seed=stream_seed(0, 0))
    mover = op.ctx.mover
    resync = mover.resync_yaw
    offsets, culprits, previous = [], Counter(), ["idle"]

    def recorded_resync() -> float:
        off = resync()
        offsets.append(abs(off))
        if abs(off) > 0.05:
            culprits[previous[0]] += 1
        return off

    def remember(i: int) -> None:
        previous[0] = op.behaviour

    mover.resync_yaw = recorded_resync
    drive(op, steps, before_act=remember)
    off = np.array(offsets)
    print(
        f"starts {len(off)}  offset > 0.05 rad: {int((off > 0.05).sum())}  > 0.2 rad: {int((off > 0.2).sum())}"
    )
    print(f"largest {off.max():.3f} rad  mean {off.mean():.4f} rad")
    print("left behind by:", ", ".join(f"{name} {n}" for name, n in culprits.most_common()))


if __name__ == "__main__":
    main()
