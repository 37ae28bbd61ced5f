"""Success rate and duration of every behaviour of the scripted operator (session 8 trace).

Session 7's ``op_succ.py`` for all behaviours, not only task attempts: runs the play operator for STEPS
control steps from one seeded scene (no recorder, no episode cuts) and prints, per behaviour: the number of
runs, the share that succeeded (a task attempt: it fired a task predicate; ``stand_up``: the block ended
upright; free behaviours: 0), the mean duration, and how many ended at their step budget.

    python attempts.py FREE_PLAY_WEIGHT STEPS
"""

import sys
from collections import defaultdict

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.datasets.human_play import make_play_env, stream_seed
from lerobot_play.envs.playroom.tasks import achieved_tasks
from lerobot_play.operators.play_operator import PlayOperator


def main() -> None:
    free_play_weight, steps = float(sys.argv[1]), int(sys.argv[2])
    env = make_play_env()
    op = PlayOperator(seed=stream_seed(0, 0), free_play_weight=free_play_weight)
    stats = defaultdict(lambda: [0, 0, 0, 0])  # attempts, successes, steps, ended at the budget
    finish = op._finish

    def counted_finish(abandoned: bool) -> None:
        row = stats[op._last.name]
        row[0] += 1
        if op._last.is_task:
            row[1] += bool(op._succeeded or achieved_tasks(op._behaviour_start, op.ctx.scene))
        elif op._last.name == "stand_up":
            row[1] += bool(op.ctx.scene.block_long_axis_up() > 0.7)
        row[2] += op._steps_in_behaviour
        row[3] += op._steps_in_behaviour > op._budget
        finish(abandoned)

    op._finish = counted_finish
    obs, _ = env.reset(seed=1)
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    for _ in range(steps):
        action = op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
        obs, _, terminated, _, _ = env.step(action)
        if terminated:
            obs, _ = env.reset()
            op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    for name, (n, ok, took, capped) in sorted(stats.items()):
        print(f"{name:20s} n={n:3d} succ={ok / n:.2f} {took / n / F.FPS:.1f}s at_budget={capped}")
    n, ok, took, capped = (sum(row[i] for row in stats.values()) for i in range(4))
    print(f"all {n} succ {ok} {took / n / F.FPS:.1f}s at_budget {capped}")


if __name__ == "__main__":
    main()
