"""In-process stages: the very functions the stock CLIs call (merge, eval-report), analyses, the report."""

from __future__ import annotations

import json
import logging
import shlex
from pathlib import Path
from typing import TYPE_CHECKING

from lerobot_play.pipeline.state import mark_started

if TYPE_CHECKING:
    from lerobot_play.pipeline.runner import Runner
    from lerobot_play.pipeline.stages import Stage

log = logging.getLogger(__name__)


def shard_roots(generation_output: Path) -> list[Path]:
    """The per-worker shard datasets of a clone/random run (``DIR/shards/shard-*``), sorted.

    The pipeline merges the shards, not ``DIR/dataset``: LeRobot's ``aggregate_metadata`` keeps the
    sources' ``meta/episodes/file_index`` values while packing the episode metadata into fewer files, so
    an already-merged dataset cannot be merged a second time (its episode files are not found).

    Raises:
        ValueError: when the run has no shards.
    """
    shards = sorted(p for p in (generation_output / "shards").glob("shard-*") if p.is_dir())
    if not shards:
        raise ValueError(f"{generation_output}: no shards/shard-* datasets; did the generation stage finish?")
    return shards


def planned_shard_roots(generation_output: Path, num_shards: int) -> list[Path]:
    """The shard datasets a clone/random run with ``num_shards`` workers writes (``shards/shard-00000``...)."""
    from lerobot_play.rollout.runner import SHARDS_DIR

    return [generation_output / SHARDS_DIR / f"shard-{i:05d}" for i in range(num_shards)]


def merge_command(executable: str, repo_id: str, output: Path, roots: list[Path]) -> list[str]:
    """The ``lerobot-edit-dataset`` merge command of ``roots`` into ``output`` (one repo id per root)."""
    repo_ids = [f"local/part{i}" for i in range(len(roots))]
    return [
        executable,
        f"--new_repo_id={repo_id}",
        f"--new_root={output}",
        "--operation.type=merge",
        f"--operation.repo_ids={repo_ids}",
        f"--operation.roots={[str(r) for r in roots]}",
    ]


def merge(stage: Stage, runner: Runner) -> None:
    """Human play + every shard of the generated play -> one dataset (``lerobot.datasets.merge_datasets``,
    what ``lerobot-edit-dataset --operation.type=merge`` calls)."""
    from lerobot.datasets import LeRobotDataset
    from lerobot.datasets.dataset_tools import merge_datasets

    human, generated = (runner.by_name[d].output for d in stage.deps)
    roots = [human, *shard_roots(generated)]
    exact = merge_command(stage.command[0], stage.params["repo_id"], stage.output, roots)
    if exact != stage.command:
        raise ValueError(
            f"{stage.name}: the generated run has shards {[str(r) for r in roots[1:]]}, the plan expected "
            f"{stage.command[-1]}; re-run its generation stage (--force='[{stage.deps[1]}]')"
        )
    runner.say(f"  merging {len(roots)} datasets into {stage.output}; by hand:\n  $ {shlex.join(exact)}")
    mark_started(stage.output, stage.fingerprint, {"command": exact, "deps": stage.deps})
    datasets = [
        LeRobotDataset(f"local/part{i}", root=root, video_backend="pyav") for i, root in enumerate(roots)
    ]
    merge_datasets(datasets, output_repo_id=stage.params["repo_id"], output_dir=stage.output)


def eval_report(stage: Stage, runner: Runner) -> None:
    """``lerobot-play eval-report`` on the eval stage's ``eval_info.json``."""
    from lerobot_play.analysis.success import write_report

    eval_dir = runner.by_name[stage.deps[0]].output
    write_report(eval_dir / "eval_info.json")


def coverage(stage: Stage, runner: Runner) -> None:
    """The coverage analysis (same code as ``lerobot-play coverage``) over human + every generated run."""
    from lerobot_play.analysis.coverage import coverage_report

    roots = [runner.by_name["record"].output] + [runner.by_name[d].output / "dataset" for d in stage.deps[1:]]
    coverage_report(roots, stage.output.with_suffix(".png"), stage.output)


def analyses(stage: Stage, runner: Runner) -> None:
    """Per-condition success from the eval JSON files, the success-vs-hours figure and the tables."""
    from lerobot_play.pipeline.results import write_analyses

    write_analyses(runner.conditions, runner.cfg, runner.out, stage.output)


def report(stage: Stage, runner: Runner) -> None:
    """``report.md`` from the analyses' JSON (itself read from the eval JSON files)."""
    from lerobot_play.pipeline.report import write_report

    write_report(runner, stage.output)


EXECUTORS = {
    "merge": merge,
    "eval_report": eval_report,
    "coverage": coverage,
    "analyses": analyses,
    "report": report,
}


def run_in_process(stage: Stage, runner: Runner) -> None:
    """Run an in-process stage by its ``kind``.

    Raises:
        ValueError: for an unknown kind.
    """
    if stage.kind not in EXECUTORS:
        raise ValueError(
            f"stage {stage.name!r}: unknown kind {stage.kind!r}; expected one of {sorted(EXECUTORS)}"
        )
    EXECUTORS[stage.kind](stage, runner)
    log.debug("stage %s wrote %s", stage.name, json.dumps(str(stage.output)))
