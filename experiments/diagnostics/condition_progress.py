"""Graded closed-loop progress of every LMP model of a pipeline run, by data condition, on a common scale.

Success is all-or-nothing, and near the floor it cannot tell the data conditions apart. This rolls out each
final LMP checkpoint of ``RUN_DIR/models/lmp/<condition>/seed<k>`` on the first ``--instances`` held-out
suite instances of every task (instance start, goal observation, 240 steps: the ``lerobot-eval`` protocol,
through :mod:`suite_rollout`) and measures, per rollout, the share of the start-to-goal gap closed at the
best step (:func:`goal_progress.task_progress`): the scene's (environment dimensions the task changes, in units
of the **human play's** std, so every condition is measured with the same yardstick) and the arm's
(end-effector distance to the goal's end-effector position). Random actions (uniform, seeded) and still
actions are measured the same way as references.

Each model is measured in its own fresh worker process, so its numbers do not depend on ``--jobs`` or on
which model ran before it. Prints one row per condition (mean +- std over seeds of the per-model means, and
the successes) and writes the per-model, per-task numbers as JSON.

    python experiments/diagnostics/condition_progress.py RUN_DIR [--instances 5] [--jobs 2] [--out FILE]
        [--conditions GLOB] [--no-references]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import torch
from goal_progress import GOAL_TYPES, policy_actor, random_actor, still_actor, task_progress

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.envs.playroom.suite import load_suite
from lerobot_play.envs.playroom.tasks import TASK_NAMES
from lerobot_play.rollout.actors import PolicyActor

REFERENCES = {"random": random_actor, "still": still_actor}


def human_env_std(run_dir: Path) -> np.ndarray:
    """The environment state's std over the run's human play (its ``meta/stats.json``)."""
    stats = json.loads((run_dir / "data" / "human" / "meta" / "stats.json").read_text())
    return np.asarray(stats[F.OBS_ENV_STATE]["std"], dtype=np.float64)


def measure(name: str, checkpoint: str | None, std: np.ndarray, instances: int) -> dict:
    """Per-task (scene closed, arm closed, successes) of one actor: a checkpoint or a reference."""
    torch.set_num_threads(1)
    torch.manual_seed(0)
    actor = policy_actor(PolicyActor(checkpoint, types=GOAL_TYPES)) if checkpoint else REFERENCES[name]
    suite, per_task = load_suite(), {}
    for task in TASK_NAMES:
        scene, arm, wins = task_progress(task, suite[task][:instances], actor, std)
        per_task[task] = {
            "scene_closed": float(np.mean(scene)) if scene else None,
            "arm_closed": float(np.mean(arm)),
            "successes": wins,
            "episodes": len(arm),
        }
    scene_means = [t["scene_closed"] for t in per_task.values() if t["scene_closed"] is not None]
    return {
        "name": name,
        "checkpoint": checkpoint,
        "scene_closed": float(np.mean(scene_means)),
        "arm_closed": float(np.mean([t["arm_closed"] for t in per_task.values()])),
        "successes": sum(t["successes"] for t in per_task.values()),
        "episodes": sum(t["episodes"] for t in per_task.values()),
        "per_task": per_task,
    }


def finished(last: Path) -> bool:
    """Whether the checkpoint ``last`` is the end of its training run (not an intermediate save)."""
    step = json.loads((last / "training_state" / "training_step.json").read_text())["step"]
    return step == json.loads((last / "pretrained_model" / "train_config.json").read_text())["steps"]


def models(run_dir: Path, pattern: str = "*") -> list[tuple[str, str]]:
    """(condition/seedK, final checkpoint) of every LMP model of the run whose condition folder matches
    ``pattern`` and whose training has finished."""
    found = []
    for seed_dir in sorted((run_dir / "models" / "lmp").glob(f"{pattern}/seed*")):
        last = seed_dir / "checkpoints" / "last"
        if seed_dir.is_dir() and last.is_dir() and finished(last):
            found.append((f"{seed_dir.parent.name}/{seed_dir.name}", str(last / "pretrained_model")))
        elif seed_dir.is_dir():
            print(f"skipping {seed_dir}: its training has not finished")
    if not found:
        raise SystemExit(f"run_dir={run_dir}: no finished models/lmp/{pattern}/seed<k> there")
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--instances", type=int, default=5)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--conditions", default="*", help="glob over the condition folders")
    parser.add_argument("--references", action=argparse.BooleanOptionalAction, default=True)
    args = parser.parse_args()
    std = human_env_std(args.run_dir)
    todo = [(name, None) for name in REFERENCES if args.references] + models(args.run_dir, args.conditions)
    names, checkpoints = zip(*todo, strict=True)
    # every model in a fresh interpreter with a fixed hash seed, as each lerobot-eval stage is: on a Zen 4 box
    # a model's numbers depended on which model its worker process had measured before
    os.environ["PYTHONHASHSEED"] = "0"
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(args.jobs, mp_context=context, max_tasks_per_child=1) as pool:
        results = list(pool.map(measure, names, checkpoints, [std] * len(todo), [args.instances] * len(todo)))
    by_condition: dict[str, list[dict]] = {}
    for result in results:
        by_condition.setdefault(result["name"].split("/")[0], []).append(result)
    print(
        f"{'condition':28s} {'seeds':>5s} {'scene gap closed':>18s} {'arm gap closed':>16s} {'successes':>10s}"
    )
    for condition, rows in by_condition.items():
        scene = np.array([r["scene_closed"] for r in rows])
        arm = np.array([r["arm_closed"] for r in rows])
        wins = "/".join(str(r["successes"]) for r in rows)
        print(
            f"{condition:28s} {len(rows):5d} {scene.mean():+8.3f} +- {scene.std():.3f} "
            f"{arm.mean():+7.3f} +- {arm.std():.3f} {wins:>10s} /{rows[0]['episodes']}"
        )
    if args.out:
        args.out.write_text(json.dumps({"instances": args.instances, "results": results}, indent=1) + "\n")


if __name__ == "__main__":
    main()
