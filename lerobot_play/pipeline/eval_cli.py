"""Stock ``lerobot-eval`` with a chosen number of rendered episodes per task (default 0: no videos).

``python -m lerobot_play.pipeline.eval_cli [--render_episodes=N] <lerobot-eval flags>`` runs LeRobot's own
``lerobot_eval.main()`` (same parser, env/policy factories, processors, ``eval_policy_all`` rollouts and
``eval_info.json``) with one change: the number of episodes rendered to video per task, which the stock
CLI fixes at 10. Rendering every step of 10 episodes per task on a CPU costs ~13 s per task (18 tasks:
~4 min per model), more than the rollouts themselves; the success numbers are the same either way.
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path

RENDER_FLAG = "--render_episodes="
"""Our one flag; every other argument goes to ``lerobot-eval`` unchanged."""
OUTPUT_DIR_FLAG = "--output_dir="


def split_args(argv: list[str]) -> tuple[int, list[str]]:
    """(episodes to render per task, the remaining lerobot-eval flags).

    Raises:
        ValueError: for a ``--render_episodes`` value that is not an integer >= 0.
    """
    render, rest = 0, []
    for arg in argv:
        if arg.startswith(RENDER_FLAG):
            value = arg[len(RENDER_FLAG) :]
            if not value.isdigit():
                raise ValueError(f"--render_episodes={value!r}: expected an integer >= 0")
            render = int(value)
        else:
            rest.append(arg)
    return render, rest


def main(argv: list[str] | None = None) -> None:
    """Run stock ``lerobot-eval`` with ``argv`` and ``--render_episodes`` videos per task."""
    from lerobot.scripts import lerobot_eval

    render, rest = split_args(list(sys.argv[1:] if argv is None else argv))
    stock = lerobot_eval.eval_policy_all

    @functools.wraps(stock)
    def eval_policy_all(*args, **kwargs):
        kwargs["max_episodes_rendered"] = render
        if render == 0:
            kwargs["videos_dir"] = None
        return stock(*args, **kwargs)

    for arg in rest:  # the stock CLI creates output_dir only through its videos folder
        if arg.startswith(OUTPUT_DIR_FLAG):
            Path(arg[len(OUTPUT_DIR_FLAG) :]).mkdir(parents=True, exist_ok=True)
    sys.argv = ["lerobot-eval", *rest]
    lerobot_eval.eval_policy_all = eval_policy_all
    try:
        lerobot_eval.main()
    finally:
        lerobot_eval.eval_policy_all = stock


if __name__ == "__main__":
    main()
