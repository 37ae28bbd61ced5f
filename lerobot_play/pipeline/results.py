"""The analyses: per-condition 18-task success read from the eval JSON files, and the paper's figures.

Every number comes from ``OUT/eval/<condition>/seed<k>/eval_info.json`` (stock ``lerobot-eval`` output),
parsed by :func:`lerobot_play.analysis.success.load_eval_info`: a model's score is the mean of its per-task
success rates (:func:`~lerobot_play.analysis.success.task_average`); a condition's is the mean +- sample
standard deviation of that score over seeds (:func:`~lerobot_play.analysis.success.seed_summary`).
"""

from __future__ import annotations

import json
import statistics
from dataclasses import asdict
from pathlib import Path

from lerobot_play.analysis.plots import Series, line_chart
from lerobot_play.analysis.success import load_eval_info, seed_summary, task_average
from lerobot_play.pipeline.config import PipelineConfig
from lerobot_play.pipeline.stages import Condition

PAPER = {
    "human_only": 65.6,
    "human_only_std": 1.2,
    "human_plus_10h_cloned": 74.6,
    "human_plus_10h_cloned_std": 1.3,
    "capacity": {"2x2048": 74.6, "2x1024": 60.3, "1x2048": 56.7, "1x1024": 54.2},
}
"""Dinyari, Sermanet & Lynch (2020): 18-task success %, LMP on 32 min human play (+ 10 h cloned)."""


def eval_info_path(out: Path, cond: Condition, seed: int) -> Path:
    """Where the eval stage of ``cond`` / ``seed`` writes stock ``lerobot-eval``'s JSON."""
    return out / "eval" / cond.slug / f"seed{seed}" / "eval_info.json"


def model_result(path: Path) -> dict:
    """One model's 18-task result from its ``eval_info.json``: mean success % and per-task counts."""
    tasks = load_eval_info(path)
    return {
        "eval_info": str(path),
        "success": 100 * task_average(tasks),
        "tasks": {t.name: {"episodes": t.episodes, "successes": t.successes} for t in tasks},
    }


def condition_result(cond: Condition, seeds: list[int], out: Path) -> dict:
    """Mean +- std (over seeds) of the 18-task success, and per-task success % averaged over seeds."""
    models = {str(seed): model_result(eval_info_path(out, cond, seed)) for seed in seeds}
    mean, std = seed_summary([m["success"] for m in models.values()])
    names = list(next(iter(models.values()))["tasks"])
    per_task = {
        name: 100
        * statistics.fmean(
            m["tasks"][name]["successes"] / m["tasks"][name]["episodes"] for m in models.values()
        )
        for name in names
    }
    return {
        **asdict(cond),
        "seeds": models,
        "mean": mean,
        "std": std,
        "per_task": per_task,
    }


def _curve(results: list[dict], added: str) -> tuple[list[float], list[float], list[float]]:
    base = [r for r in results if r["added"] is None]  # none when ``--only`` left human play out
    picked = base[:1] + sorted(
        (r for r in results if r["added"] == added and not r["variant"]), key=lambda r: r["hours"]
    )
    return [r["hours"] for r in picked], [r["mean"] for r in picked], [r["std"] for r in picked]


def write_analyses(conditions: list[Condition], cfg: PipelineConfig, out: Path, output: Path) -> dict:
    """``success.json`` (every condition) and ``success_vs_hours.png`` (the main figure) into ``output``'s folder."""
    results = [condition_result(c, cfg.lmp.seeds, out) for c in conditions]
    output.parent.mkdir(parents=True, exist_ok=True)
    series = [Series("human + cloned", *_curve(results, "cloned"))]
    if any(r["added"] == "random" for r in results):
        series.append(Series("human + random", *_curve(results, "random")))
    series = [line for line in series if line.x]  # ``--only`` may leave a curve without points
    png = output.with_name("success_vs_hours.png")
    title = f"18-task success vs play added ({len(cfg.lmp.seeds)} seed(s), error bars: std over seeds)"
    if series:
        line_chart(series, png, title, "play added to human play (h)", "18-task success (%)", upper=100)
    figure = png.name if series else None
    data = {"conditions": results, "seeds": cfg.lmp.seeds, "figure": figure, "paper": PAPER}
    output.write_text(json.dumps(data, indent=1))
    return data
