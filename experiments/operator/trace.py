"""One behaviour per line of a continuous operator trace (session 10): what ran, whether it achieved a task,
whether it hit its 10 s budget, and where the hand, the block, the drawer and the door were at its end.

Runs the play operator for STEPS control steps from the seed-0 scene, with no recorder, no episode cuts and
no stuck resets (only a physics instability resets the scene), so a state the operator cannot leave shows as
a long run of failures.

    python trace.py STEPS [clip_only] > trace.txt

``clip_only`` runs it with the controller as it was before session 10: joint targets clipped at the joint
ranges, no re-solve (``DeltaEEController._resolve_at_limits`` made a no-op).
"""

import sys

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.datasets.human_play import make_play_env, stream_seed
from lerobot_play.envs.playroom.controller import DeltaEEController
from lerobot_play.envs.playroom.tasks import achieved_tasks
from lerobot_play.operators.play_operator import PlayOperator


def main() -> None:
    steps = int(sys.argv[1])
    if sys.argv[2:] == ["clip_only"]:
        DeltaEEController._resolve_at_limits = lambda self, q: None
    env = make_play_env()
    op = PlayOperator(seed=stream_seed(0, 0))
    finish, now = op._finish, [0]

    def logged_finish(abandoned: bool) -> None:
        s, last = op.ctx.scene, op._last
        ok = bool(op._succeeded or achieved_tasks(op._behaviour_start, s)) if last.is_task else None
        budget = "BUDGET" if op._steps_in_behaviour > op._budget else ""
        print(
            f"{now[0] / F.FPS:7.1f} {last.name:18s} {ok!s:5s} {budget:6s} ee={s.ee_pos.round(3)} "
            f"blk={s.block_pos.round(3)} dr={s.drawer:.3f} door={s.door:.3f}"
        )
        finish(abandoned)

    op._finish = logged_finish
    obs, _ = env.reset(seed=1)
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    for i in range(steps):
        now[0] = i
        action = op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
        obs, _, terminated, _, info = env.step(action)
        if terminated:
            print(f"RESET {i / F.FPS:.1f} {info.get('unstable_reason')}")
            obs, _ = env.reset()
            op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])


if __name__ == "__main__":
    main()
