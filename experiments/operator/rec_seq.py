"""The behaviour sequence of a real ``record_play`` run (same seeds as ``lerobot-play record --seed=0``).

Prints one line per finished behaviour between control steps T0 and T1: the step, the behaviour, its
duration, whether a task predicate fired, whether it ended as abandoned, the block position, how upright the
block is and the drawer opening.

    python experiments/operator/rec_seq.py T0 T1 MINUTES
"""

import sys
import tempfile

import numpy as np

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.datasets.human_play import make_play_env, record_play
from lerobot_play.datasets.writer import PlayDatasetWriter
from lerobot_play.operators.play_operator import BehaviourEnd, PlayOperator


def main() -> None:
    t0, t1, minutes = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
    step = [0]

    def log(end: BehaviourEnd) -> None:
        if t0 <= step[0] <= t1:
            s, ok = end.scene, end.is_task and bool(end.achieved)
            print(
                f"{step[0]:6d} {end.name:18s} {end.steps / F.FPS:4.1f}s ok={int(ok)} "
                f"ab={int(end.abandoned)} block={np.round(s.block_pos, 3)} up={s.block_long_axis_up():.2f} "
                f"drawer={s.drawer:.2f}",
                flush=True,
            )

    class CountingOperator(PlayOperator):
        def act(self, agent_pos, environment_state):
            step[0] += 1
            return super().act(agent_pos, environment_state)

    with (
        tempfile.TemporaryDirectory() as tmp,
        PlayDatasetWriter(f"{tmp}/play", "local/trace", source="human", producer="trace") as writer,
    ):
        record_play(
            writer,
            total_frames=int(minutes * 60 * F.FPS),
            episode_frames=60 * F.FPS,
            seed=0,
            env=make_play_env(),
            operator_factory=lambda seed: CountingOperator(seed=seed, on_behaviour_end=log),
        )


if __name__ == "__main__":
    main()
