"""Stock ``lerobot-eval`` with a chosen number of rendered episodes per task (default 0: no videos), each
task seeded on its own.

``python -m lerobot_play.pipeline.eval_cli [--render_episodes=N] <lerobot-eval flags>`` runs LeRobot's own
``lerobot_eval.main()`` (same parser, env/policy factories, processors, ``eval_policy_all`` rollouts and
``eval_info.json``) with two changes:

- the number of episodes rendered to video per task, which the stock CLI fixes at 10. Rendering every
  step of 10 episodes per task on a CPU costs ~13 s per task (18 tasks: ~4 min per model), more than the
  rollouts themselves; the success numbers are the same either way.
- each task starts from ``set_seed(--seed)`` (Python, numpy and torch), as the stock CLI does once before
  its first task. The env seeds are the same (episode k of every task resets with ``seed + k``), but the
  stock run draws the policy's samples (LMP plans, Play-BC actions) from one stream across all tasks, so a
  task's episodes depended on which tasks ran before it. Here they are a function of the checkpoint,
  ``--seed``, ``--eval.n_episodes`` and ``--eval.batch_size`` only, so ``lerobot-play eval --shards=N``
  (:mod:`lerobot_play.pipeline.eval_shards`) reproduces a one-process run task by task. Exact for
  sequential tasks (``--env.max_parallel_tasks=1``, the default); threaded tasks share the global streams.

After each task it prints one line ``eval_cli: task done: <task_group> <successes>/<episodes>``
(:data:`TASK_DONE`), which the sharded eval reads from the shards' logs to show progress.
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path

RENDER_FLAG = "--render_episodes="
"""Our one flag; every other argument goes to ``lerobot-eval`` unchanged."""
OUTPUT_DIR_FLAG = "--output_dir="
TASK_DONE = "eval_cli: task done:"
"""Start of the line printed after each task: ``<TASK_DONE> <task_group> <successes>/<episodes>``."""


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


def seeded_per_task(run_one):
    """LeRobot's ``run_one`` (one task's rollouts) that first calls ``set_seed(start_seed)`` and then
    prints the :data:`TASK_DONE` line."""
    from lerobot.utils.random_utils import set_seed

    @functools.wraps(run_one)
    def run_task(task_group, task_id, env, **kwargs):
        if kwargs.get("start_seed") is not None:
            set_seed(kwargs["start_seed"])
        result = run_one(task_group, task_id, env, **kwargs)
        successes = result[2].get("successes") or []
        print(f"{TASK_DONE} {task_group} {sum(map(bool, successes))}/{len(successes)}", flush=True)
        return result

    return run_task


def main(argv: list[str] | None = None) -> None:
    """Run stock ``lerobot-eval`` with ``argv``, ``--render_episodes`` videos per task and per-task seeds."""
    from lerobot.scripts import lerobot_eval

    render, rest = split_args(list(sys.argv[1:] if argv is None else argv))
    stock, stock_run_one = lerobot_eval.eval_policy_all, lerobot_eval.run_one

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
    lerobot_eval.run_one = seeded_per_task(stock_run_one)  # eval_policy_all looks it up at each call
    try:
        lerobot_eval.main()
    finally:
        lerobot_eval.eval_policy_all, lerobot_eval.run_one = stock, stock_run_one


if __name__ == "__main__":
    main()
