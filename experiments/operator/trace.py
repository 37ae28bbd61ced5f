"""One behaviour per line of a continuous operator trace: what ran, whether it achieved a task, whether it
hit its 10 s budget, and where the hand, the block, the drawer and the door were at its end.

Runs the play operator for STEPS control steps from the seed-0 scene (:mod:`drive`: no recorder, no
episode cuts and no stuck resets; only a physics instability resets the scene), so a state the operator
cannot leave shows as a long run of failures.

    python experiments/operator/trace.py STEPS > trace.txt

The controller is today's (joint targets re-solved at the joint limits). The trace of the controller before
that change (``trace_v6_clip_only.txt`` in ``results/cpu/extra/operator_v6/``) came from the old controller
patched in place; run this script at a commit before the change to reproduce it.
"""

import sys

from drive import drive

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.datasets.human_play import stream_seed
from lerobot_play.operators.play_operator import BehaviourEnd, PlayOperator


def main() -> None:
    steps, now = int(sys.argv[1]), [0]

    def log(end: BehaviourEnd) -> None:
        s = end.scene
        ok = bool(end.achieved) if end.is_task else None
        budget = "BUDGET" if end.at_budget else ""
        print(
            f"{now[0] / F.FPS:7.1f} {end.name:18s} {ok!s:5s} {budget:6s} ee={s.ee_pos.round(3)} "
            f"blk={s.block_pos.round(3)} dr={s.drawer:.3f} door={s.door:.3f}"
        )

    def unstable(i: int, info: dict) -> None:
        print(f"RESET {i / F.FPS:.1f} {info.get('unstable_reason')}")

    def tick(i: int) -> None:
        now[0] = i

    drive(
        PlayOperator(seed=stream_seed(0, 0), on_behaviour_end=log),
        steps,
        before_act=tick,
        on_unstable=unstable,
    )


if __name__ == "__main__":
    main()
