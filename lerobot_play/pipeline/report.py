"""``report.md`` of a pipeline run: config, data sizes, seeds, hardware, commands, results on each eval
suite, paper numbers.

The success numbers are read from ``analyses/success.json``, which :mod:`lerobot_play.pipeline.results`
computed from the eval JSON files of the same run.
"""

from __future__ import annotations

import json
import os
import platform
import shlex
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING

from lerobot_play.envs.playroom.config import SUITE_VERSIONS
from lerobot_play.pipeline.results import suite_view
from lerobot_play.pipeline.state import read_state

if TYPE_CHECKING:
    from lerobot_play.pipeline.runner import Runner


def hardware() -> dict:
    """CPU model, cores, GPU (if torch sees one), the library versions and the float kernels in use."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    versions = {}
    for dist in ("lerobot", "torch", "mujoco", "gymnasium", "lerobot_policy_play"):
        try:
            versions[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            versions[dist] = "not installed"
    import torch

    from lerobot_play.numerics import describe

    gpu = torch.cuda.get_device_name(0) if torch.cuda.is_available() else "none (CPU only)"
    hw = {"cpu": cpu, "cores": os.cpu_count(), "gpu": gpu, "python": platform.python_version(), **versions}
    return {**hw, "numerics": describe()}


def dataset_summary(root: Path) -> dict:
    """Episodes, frames and minutes per ``source`` of a play dataset (read through its Arrow table)."""
    import numpy as np

    from lerobot_play.datasets import features as F
    from lerobot_play.rollout.columns import read_columns

    info = json.loads((root / "meta" / "info.json").read_text())
    cols = read_columns(root, (F.SOURCE_KEY, "episode_index"))
    out = {}
    for source in dict.fromkeys(cols[F.SOURCE_KEY].astype(str).tolist()):
        mask = cols[F.SOURCE_KEY].astype(str) == source
        frames = int(mask.sum())
        episodes = int(np.unique(cols["episode_index"][mask]).size)
        out[source] = {"episodes": episodes, "frames": frames, "minutes": round(frames / info["fps"] / 60, 2)}
    return out


def _success_tables(success: dict) -> list[str]:
    conds = success["conditions"]
    lines = [
        "| condition | added | hours added | seeds | 18-task success % (mean +- std) | per seed |",
        "|---|---|---:|---:|---:|---|",
    ]
    for c in conds:
        per_seed = ", ".join(f"{s}: {m['success']:.1f}" for s, m in c["seeds"].items())
        lines.append(
            f"| {c['name']} | {c['added'] or '-'} | {c['hours']:g} | {len(c['seeds'])} | "
            f"{c['mean']:.1f} +- {c['std']:.1f} | {per_seed} |"
        )
    lines += ["", "Per task (success %, mean over seeds):", ""]
    tasks = list(conds[0]["per_task"])
    lines.append("| task | " + " | ".join(c["name"] for c in conds) + " |")
    lines.append("|---|" + "---:|" * len(conds))
    for task in tasks:
        lines.append(f"| {task} | " + " | ".join(f"{c['per_task'][task]:.0f}" for c in conds) + " |")
    return lines


def _mean_std(c: dict | None) -> str:
    return f"{c['mean']:.1f} +- {c['std']:.1f} %" if c else "not in this run (`--only`)"


def _suites_table(success: dict) -> list[str]:
    """One row per condition: its 18-task success on each suite (mean +- std over seeds)."""
    suites = success["suites"]
    views = [suite_view(success, suite)["conditions"] for suite in suites]
    lines = [
        "| condition | added | hours added | seeds | "
        + " | ".join(f"`{suite}` suite: 18-task success % (mean +- std)" for suite in suites)
        + " |",
        "|---|---|---:|---:|" + "---:|" * len(suites),
    ]
    for row in zip(*views, strict=True):
        c = row[0]
        cells = " | ".join(f"{r['mean']:.1f} +- {r['std']:.1f}" for r in row)
        lines.append(f"| {c['name']} | {c['added'] or '-'} | {c['hours']:g} | {len(c['seeds'])} | {cells} |")
    return lines


def _paper_lines(success: dict, coverage: list[dict]) -> list[str]:
    """The paper's numbers beside this run's, one column per suite."""
    paper, suites = success["paper"], success["suites"]
    views = [suite_view(success, suite)["conditions"] for suite in suites]
    shipped = [[c for c in view if not c["variant"]] for view in views]

    def row(label: str, theirs: str, picked: Sequence[dict | None]) -> str:
        return f"| {label} | {theirs} | " + " | ".join(_mean_std(c) for c in picked) + " |"

    def of(added: str | None) -> list[list[dict]]:  # per suite, that added play's conditions by hours
        return [[c for c in conds if c["added"] == added] for conds in shipped]

    lines = [
        "| | paper (32 min human, 10 h cloned, 2x2048 Play-BC, paper-size LMP) | "
        + " | ".join(f"this run, `{suite}` suite" for suite in suites)
        + " |",
        "|---|---|" + "---|" * len(suites),
        row(
            "human only",
            f"{paper['human_only']} +- {paper['human_only_std']} %",
            [conds[0] if conds else None for conds in of(None)],
        ),
    ]
    theirs = f"{paper['human_plus_10h_cloned']} +- {paper['human_plus_10h_cloned_std']} % (+10 h)"
    for picked in zip(*of("cloned"), strict=True):
        lines.append(row(f"+ cloned ({picked[0]['hours']:g} h here)", theirs, picked))
    for picked in zip(*of("random"), strict=True):
        lines.append(row(f"+ random ({picked[0]['hours']:g} h)", "lowers success", picked))
    lines += ["", "Coverage (paper: human play adds cells 10-16x faster per hour than cloned play):", ""]
    lines += [
        f"- {c['source']}: {c['new_cells']} new cells, {c['new_cells_per_hour']:.0f} per hour"
        for c in coverage
    ]
    return lines


def _pooled(c: dict) -> str:
    """``successes / episodes`` of a condition, summed over its seeds and tasks."""
    tasks = [t for m in c["seeds"].values() for t in m["tasks"].values()]
    return f"{sum(t['successes'] for t in tasks)} / {sum(t['episodes'] for t in tasks)}"


def _variant_lines(success: dict, coverage: list[dict]) -> list[str]:
    """Each sweep variant next to the shipped condition it varies (same added play, same hours)."""
    variants = [c for c in success["conditions"] if c["variant"]]
    if not variants:
        return [
            "Play-BC capacity and clone episode length sweeps: off in this config "
            "(`--play_bc.capacities`, `--play.extra_episode_seconds`)."
        ]
    rates = {c["source"]: c["new_cells_per_hour"] for c in coverage}

    def rate(c: dict) -> str:  # coverage labels a source "cloned (<generator>)" when there are several
        found = [v for k, v in rates.items() if k.endswith(f"({c['generator']})")]
        return f"{found[0]:.0f}" if found else "n/a"

    keys = {(c["added"], c["hours"]) for c in variants}
    shipped = [c for c in success["conditions"] if not c["variant"] and (c["added"], c["hours"]) in keys]
    lines = [
        "| variant | condition | seeds | 18-task success % (mean +- std) | per seed | pooled successes "
        "| new cells / hour of its cloned play |",
        "|---|---|---:|---:|---|---:|---:|",
    ]
    for c in shipped + variants:
        per_seed = ", ".join(f"{m['success']:.1f}" for m in c["seeds"].values())
        lines.append(
            f"| {c['variant'] or 'shipped'} | {c['name']} | {len(c['seeds'])} | {c['mean']:.1f} +- "
            f"{c['std']:.1f} | {per_seed} | {_pooled(c)} | {rate(c)} |"
        )
    if not shipped:
        lines.append("\nThe shipped condition these vary is not in this run (`--only`).")
    lines.append(f"\nPaper, Play-BC capacity vs success %: {success['paper']['capacity']}.")
    return lines


def _suite_heading(suite: str) -> str:
    return f"### `{suite}` suite (`--env.suite={suite}`, instances `suite_{SUITE_VERSIONS[suite]}`)"


def _suite_sections(success: dict) -> list[str]:
    """With several suites, every suite's success side by side; then each suite's tables."""
    lines = _suites_table(success) + [""] if len(success["suites"]) > 1 else []
    for suite in success["suites"]:
        lines += [_suite_heading(suite), ""] + _success_tables(suite_view(success, suite)) + [""]
    return lines[:-1]


def _variant_sections(success: dict, coverage: list[dict]) -> list[str]:
    """The sweep table of each suite (one line when the sweeps are off)."""
    if not any(c["variant"] for c in success["conditions"]):
        return _variant_lines(suite_view(success, success["suites"][0]), coverage)
    lines: list[str] = []
    for suite in success["suites"]:
        lines += [_suite_heading(suite), ""] + _variant_lines(suite_view(success, suite), coverage) + [""]
    return lines[:-1]


def write_report(runner: Runner, output: Path) -> None:
    """Write ``report.md`` for the run of ``runner``."""
    from lerobot_play.analysis.coverage import format_table

    cfg, out = runner.cfg, runner.out
    success = json.loads((out / "analyses" / "success.json").read_text())
    coverage = json.loads((out / "analyses" / "coverage.json").read_text())
    hw = hardware()
    lines = [f"# lerobot-play pipeline report: `{cfg.name}`", "", cfg.description, ""]
    if cfg.only:
        lines += [
            f"Only the stages matching `--only={cfg.only}` (and those they need) ran for this report.",
            "",
        ]
    lines += ["## Config", "", "```json", json.dumps(_config_json(out), indent=1), "```", ""]
    lines += ["## Hardware", ""] + [f"- {k}: {v}" for k, v in hw.items()] + [""]
    lines += ["## Data", "", "| dataset | source | episodes | frames | minutes |", "|---|---|---:|---:|---:|"]
    for stage in runner.stages:
        if stage.group in ("record", "cloned", "random"):
            root = stage.output if stage.group == "record" else stage.output / "dataset"
            for source, s in dataset_summary(root).items():
                lines.append(
                    f"| {stage.name} (`{root}`) | {source} | {s['episodes']} | {s['frames']} | {s['minutes']} |"
                )
    suites = ", ".join(f"`{suite}`" for suite in success["suites"])
    lines += [
        "",
        f"LMP seeds: {success['seeds']}. Eval: `{cfg.eval.task}` tasks, {cfg.eval.n_episodes} episodes per "
        f"task, {cfg.eval.episode_length} steps, on the held-out instances of each suite: {suites}.",
        "",
    ]
    lines += ["## 18-task success (read from the eval JSON files)", ""] + _suite_sections(success)
    if success["figure"]:
        lines += ["", f"![success vs hours](analyses/{success['figure']})", ""]
    lines += ["## Paper vs this run", ""] + _paper_lines(success, coverage) + [""]
    lines += ["## Coverage", "", format_table(coverage), "![coverage](analyses/coverage.png)", ""]
    lines += ["## Capacity / episode length", ""] + _variant_sections(success, coverage) + [""]
    lines += ["## Stages and commands", "", "| stage | seconds | command |", "|---|---:|---|"]
    for stage in runner.stages:
        state = read_state(stage.output) or {}
        seconds = f"{state['seconds']:.0f}" if "seconds" in state else "(this stage)"
        command = state.get("command") or stage.command  # merges record their exact shard list
        shown = (
            shlex.join(command)
            if stage.kind in ("command", "merge", "eval_report", "coverage")
            else "(in-process)"
        )
        lines.append(f"| {stage.name} | {seconds} | `{shown}` |")
    output.write_text("\n".join(lines) + "\n")


def _config_json(out: Path) -> dict:
    path = out / "pipeline_config.json"
    return json.loads(path.read_text()) if path.is_file() else {}
