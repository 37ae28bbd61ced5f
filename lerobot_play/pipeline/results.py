"""The analyses: per-condition 18-task success on each eval suite, read from the eval JSON files, and the
paper's figures.

Every number comes from the stock ``lerobot-eval`` output ``eval_info.json`` of each model and suite (its
folder: :func:`~lerobot_play.pipeline.stages.eval_dir`), parsed by
:func:`lerobot_play.analysis.success.load_eval_info`: a model's score on a suite is the mean of its per-task
success rates (:func:`~lerobot_play.analysis.success.task_average`); a condition's is the mean +- sample
standard deviation of that score over seeds (:func:`~lerobot_play.analysis.success.seed_summary`), for each
suite apart.
"""

from __future__ import annotations

import json
import statistics
from dataclasses import asdict
from pathlib import Path

from lerobot_play.analysis.plots import Series, line_chart
from lerobot_play.analysis.success import load_eval_info, seed_summary, task_average
from lerobot_play.pipeline.config import PipelineConfig
from lerobot_play.pipeline.stages import Condition, eval_dir

PAPER = {
    "human_only": 65.6,
    "human_only_std": 1.2,
    "human_plus_10h_cloned": 74.6,
    "human_plus_10h_cloned_std": 1.3,
    "capacity": {"2x2048": 74.6, "2x1024": 60.3, "1x2048": 56.7, "1x1024": 54.2},
}
"""Dinyari, Sermanet & Lynch (2020): 18-task success %, LMP on 32 min human play (+ 10 h cloned)."""


def eval_info_path(out: Path, cond: Condition, seed: int, suite: str) -> Path:
    """Where the eval stage of ``cond`` / ``seed`` / ``suite`` writes stock ``lerobot-eval``'s JSON."""
    return eval_dir(out, cond.slug, seed, suite) / "eval_info.json"


def model_result(path: Path) -> dict:
    """One model's 18-task result from its ``eval_info.json``: mean success % and per-task counts."""
    tasks = load_eval_info(path)
    return {
        "eval_info": str(path),
        "success": 100 * task_average(tasks),
        "tasks": {t.name: {"episodes": t.episodes, "successes": t.successes} for t in tasks},
    }


def suite_result(cond: Condition, seeds: list[int], out: Path, suite: str) -> dict:
    """On ``suite``: each seed's result, the mean +- std (over seeds) of the 18-task success, and per-task
    success % averaged over seeds."""
    models = {str(seed): model_result(eval_info_path(out, cond, seed, suite)) for seed in seeds}
    mean, std = seed_summary([m["success"] for m in models.values()])
    names = list(next(iter(models.values()))["tasks"])
    per_task = {
        name: 100
        * statistics.fmean(
            m["tasks"][name]["successes"] / m["tasks"][name]["episodes"] for m in models.values()
        )
        for name in names
    }
    return {"seeds": models, "mean": mean, "std": std, "per_task": per_task}


def condition_result(cond: Condition, seeds: list[int], out: Path, suites: list[str]) -> dict:
    """The condition's fields and its :func:`suite_result` on each of ``suites`` (key ``suites``)."""
    return {**asdict(cond), "suites": {suite: suite_result(cond, seeds, out, suite) for suite in suites}}


def suite_view(success: dict, suite: str) -> dict:
    """``success`` (``success.json``) with each condition's result on ``suite`` in place of its
    ``suites``: a condition then has ``seeds``, ``mean``, ``std`` and ``per_task`` of its own."""
    conditions = [
        {**{k: v for k, v in c.items() if k != "suites"}, **c["suites"][suite]} for c in success["conditions"]
    ]
    return {**success, "conditions": conditions}


def _curve(results: list[dict], added: str) -> tuple[list[float], list[float], list[float]]:
    base = [r for r in results if r["added"] is None]  # none when ``--only`` left human play out
    picked = base[:1] + sorted(
        (r for r in results if r["added"] == added and not r["variant"]), key=lambda r: r["hours"]
    )
    return [r["hours"] for r in picked], [r["mean"] for r in picked], [r["std"] for r in picked]


def success_series(success: dict) -> list[Series]:
    """The lines of the main figure: human + cloned (and + random) play against hours added, one line per
    suite (labelled with it when there are several); lines without points are left out."""
    suites = success["suites"]
    series = []
    for suite in suites:
        view = suite_view(success, suite)["conditions"]
        tag = f", {suite} suite" if len(suites) > 1 else ""
        for added in ("cloned", "random"):
            if added == "cloned" or any(r["added"] == added for r in view):
                series.append(Series(f"human + {added}{tag}", *_curve(view, added)))
    return [line for line in series if line.x]  # ``--only`` may leave a curve without points


def write_analyses(conditions: list[Condition], cfg: PipelineConfig, out: Path, output: Path) -> dict:
    """``success.json`` (every condition on every suite of ``cfg.eval.suites``) and
    ``success_vs_hours.png`` (the main figure) into ``output``'s folder."""
    suites = cfg.eval.suites
    results = [condition_result(c, cfg.lmp.seeds, out, suites) for c in conditions]
    output.parent.mkdir(parents=True, exist_ok=True)
    data = {"suites": suites, "conditions": results, "seeds": cfg.lmp.seeds, "figure": None, "paper": PAPER}
    series = success_series(data)
    png = output.with_name("success_vs_hours.png")
    title = f"18-task success vs play added ({len(cfg.lmp.seeds)} seed(s), error bars: std over seeds)"
    if series:
        line_chart(series, png, title, "play added to human play (h)", "18-task success (%)", upper=100)
        data["figure"] = png.name
    output.write_text(json.dumps(data, indent=1))
    return data
