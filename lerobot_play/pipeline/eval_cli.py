"""Stock ``lerobot-eval`` with a chosen number of rendered episodes per task (default 0: no videos), each
task seeded on its own, and optionally only the tasks no other process has claimed.

``python -m lerobot_play.pipeline.eval_cli [--render_episodes=N] [--claim_dir=DIR] <lerobot-eval flags>``
runs LeRobot's own ``lerobot_eval.main()`` (same parser, env/policy factories, processors,
``eval_policy_all`` rollouts and ``eval_info.json``) with these changes:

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
- with ``--claim_dir=DIR``, the tasks of ``--env.task`` form a work queue shared with every other process
  given the same ``DIR``: before each task (in ``--env.task`` order, one at a time) the process claims it by
  creating ``DIR/<task_group>__<task_id>`` (exclusive create, the file holds its pid) and runs it; a task
  another process has claimed is skipped, its env closed without a reset (LeRobot builds a Playroom task's
  simulator at its first reset, so a skipped task costs no simulator). ``eval_info.json`` and
  ``task_descriptions.json`` hold the tasks this process ran, in the stock structure (``per_task`` empty
  when it claimed none), with ``overall.eval_s`` the seconds spent in them. ``lerobot-play eval --shards=N``
  starts its shards this way.

- a Playroom eval (``--env.type=playroom``) that renders no video leaves the overview map out of the
  observations (``--env.overview=false`` unless the command sets it): the map only feeds the videos, and
  drawing it and converting it to float cost a third of an LMP eval's time on a CPU. The results are the
  same either way.

After each task it prints one line ``eval_cli: task done: <task_group> <successes>/<episodes>``
(:data:`TASK_DONE`), which the sharded eval reads from the shards' logs to show progress.
"""

from __future__ import annotations

import functools
import os
import sys
from pathlib import Path
from typing import NamedTuple

RENDER_FLAG = "--render_episodes="
CLAIM_FLAG = "--claim_dir="
"""Our two flags; every other argument goes to ``lerobot-eval`` unchanged."""
OUTPUT_DIR_FLAG = "--output_dir="
OVERVIEW_FLAG = "--env.overview="
PLAYROOM_FLAG = "--env.type=playroom"
OBS_TYPE_FLAG = "--env.obs_type="
TASK_DONE = "eval_cli: task done:"
"""Start of the line printed after each task: ``<TASK_DONE> <task_group> <successes>/<episodes>``."""
CLAIM_SEPARATOR = "__"
"""A claim file is named ``<task_group><CLAIM_SEPARATOR><task_id>``."""


class EvalArgs(NamedTuple):
    """The command line of :func:`main`: our own flags' values and the lerobot-eval flags."""

    render_episodes: int
    claim_dir: Path | None
    rest: list[str]


def split_args(argv: list[str]) -> EvalArgs:
    """Episodes to render per task (default 0), the claim folder (default None: run every task), and the
    remaining lerobot-eval flags in their order.

    Raises:
        ValueError: for a ``--render_episodes`` value that is not an integer >= 0, or an empty ``--claim_dir``.
    """
    render, claim_dir, rest = 0, None, []
    for arg in argv:
        if arg.startswith(RENDER_FLAG):
            value = arg[len(RENDER_FLAG) :]
            if not value.isdigit():
                raise ValueError(f"--render_episodes={value!r}: expected an integer >= 0")
            render = int(value)
        elif arg.startswith(CLAIM_FLAG):
            value = arg[len(CLAIM_FLAG) :]
            if not value:
                raise ValueError("--claim_dir='': expected a folder for the task claims")
            claim_dir = Path(value)
        else:
            rest.append(arg)
    return EvalArgs(render, claim_dir, rest)


def overview_flag(render_episodes: int, rest: list[str]) -> list[str]:
    """The lerobot-eval flags with ``--env.overview=false`` added for a Playroom eval that renders no video
    and does not choose itself.

    Raises:
        ValueError: for videos asked of a state-observation Playroom without its overview map
            (``--env.overview=false`` with ``--render_episodes`` > 0): it has no other image to render (the
            ``pixels_*`` obs types render their camera).
    """
    chosen = [arg[len(OVERVIEW_FLAG) :] for arg in rest if arg.startswith(OVERVIEW_FLAG)]
    if PLAYROOM_FLAG not in rest:
        return rest
    if not chosen:
        return [*rest, f"{OVERVIEW_FLAG}false"] if render_episodes == 0 else rest
    obs_type = [arg[len(OBS_TYPE_FLAG) :] for arg in rest if arg.startswith(OBS_TYPE_FLAG)]
    cameras = bool(obs_type) and obs_type[-1].startswith("pixels")  # videos from the cameras instead
    if render_episodes > 0 and chosen[-1].lower() == "false" and not cameras:
        raise ValueError(
            f"--env.overview={chosen[-1]}: --render_episodes={render_episodes} renders videos from the "
            "overview map; drop --env.overview=false or set --render_episodes=0"
        )
    return rest


def claim_path(claim_dir: Path, task_group: str, task_id: int) -> Path:
    """The file whose creation claims task ``task_id`` of ``task_group``."""
    return claim_dir / f"{task_group}{CLAIM_SEPARATOR}{task_id}"


def claim(claim_dir: Path, task_group: str, task_id: int) -> bool:
    """Claim a task for this process: True when nobody had (its claim file is now created, holding this
    process's pid), False when another claimer holds it. Atomic across processes (exclusive create)."""
    try:
        fd = os.open(claim_path(claim_dir, task_group, task_id), os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return False
    with os.fdopen(fd, "w") as file:
        file.write(f"{os.getpid()}\n")
    return True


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


def claimed_tasks(run_all, claim_dir: Path):
    """``eval_policy_all`` (``run_all``) over the tasks of ``envs`` that :func:`claim` gets, one at a time
    in their order, as one stock eval info of those tasks.

    A task claimed elsewhere has its env closed and removed from ``envs`` (the caller's dict), so
    ``lerobot_eval.main()`` writes the descriptions of the tasks run here only.
    """
    from lerobot_play.pipeline.eval_merge import eval_info

    @functools.wraps(run_all)
    def eval_policy_all(envs, *args, **kwargs):
        infos = []
        for task_group, task_id, env in _flat(envs):
            if claim(claim_dir, task_group, task_id):
                infos.append(run_all({task_group: {task_id: env}}, *args, **kwargs))
            else:
                env.close()
                _drop(envs, task_group, task_id)
        per_task = [task for info in infos for task in info["per_task"]]
        return eval_info(per_task, sum(info["overall"]["eval_s"] for info in infos))

    return eval_policy_all


def _flat(envs: dict) -> list[tuple]:
    """The ``(task_group, task_id, env)`` of a ``{task_group: {task_id: env}}`` dict, in its order."""
    return [(group, task_id, env) for group, tasks in envs.items() for task_id, env in tasks.items()]


def _drop(envs: dict, task_group: str, task_id: int) -> None:
    """Remove one task from a ``{task_group: {task_id: env}}`` dict, and its group once empty."""
    del envs[task_group][task_id]
    if not envs[task_group]:
        del envs[task_group]


def main(argv: list[str] | None = None) -> None:
    """Run stock ``lerobot-eval`` with ``argv``, ``--render_episodes`` videos per task, per-task seeds, and
    with ``--claim_dir`` only the tasks this process claims."""
    from lerobot.scripts import lerobot_eval

    render, claim_dir, rest = split_args(list(sys.argv[1:] if argv is None else argv))
    rest = overview_flag(render, rest)
    stock, stock_run_one = lerobot_eval.eval_policy_all, lerobot_eval.run_one
    run_all = stock if claim_dir is None else claimed_tasks(stock, claim_dir)

    @functools.wraps(stock)
    def eval_policy_all(*args, **kwargs):
        kwargs["max_episodes_rendered"] = render
        if render == 0:
            kwargs["videos_dir"] = None
        return run_all(*args, **kwargs)

    for arg in rest:  # the stock CLI creates output_dir only through its videos folder
        if arg.startswith(OUTPUT_DIR_FLAG):
            Path(arg[len(OUTPUT_DIR_FLAG) :]).mkdir(parents=True, exist_ok=True)
    if claim_dir is not None:
        claim_dir.mkdir(parents=True, exist_ok=True)
    sys.argv = ["lerobot-eval", *rest]
    lerobot_eval.eval_policy_all = eval_policy_all
    lerobot_eval.run_one = seeded_per_task(stock_run_one)  # eval_policy_all looks it up at each call
    try:
        lerobot_eval.main()
    finally:
        lerobot_eval.eval_policy_all, lerobot_eval.run_one = stock, stock_run_one


if __name__ == "__main__":
    main()
