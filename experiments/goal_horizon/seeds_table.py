"""Markdown tables of 18-task success over seeds, from stock ``lerobot-eval`` JSON files.

    python experiments/goal_horizon/seeds_table.py NAME=EVAL_INFO[,EVAL_INFO...] [NAME=...]

Prints, per NAME: the seeds' 18-task success (mean +- sample std, and each seed's), then a per-task
table (successes over all seeds' episodes). Uses the pipeline report's own reader
(``lerobot_play.pipeline.results.model_result``) and its statistics
(``lerobot_play.analysis.success.seed_summary``).
"""

from __future__ import annotations

import sys
from pathlib import Path

from lerobot_play.analysis.success import seed_summary
from lerobot_play.pipeline.results import model_result


def main(groups: list[str]) -> None:
    results = {}
    for group in groups:
        name, paths = group.split("=", 1)
        results[name] = [model_result(Path(p)) for p in paths.split(",")]
    print("| model | seeds | 18-task success % (mean +- std) | per seed (successes / episodes) |")
    print("|---|---:|---:|---|")
    for name, models in results.items():
        mean, std = seed_summary([m["success"] for m in models])
        per_seed = ", ".join(
            f"{sum(t['successes'] for t in m['tasks'].values())}/{sum(t['episodes'] for t in m['tasks'].values())}"
            for m in models
        )
        print(f"| {name} | {len(models)} | {mean:.1f} +- {std:.1f} | {per_seed} |")
    print()
    print("| task | " + " | ".join(results) + " |")
    print("|---|" + "---:|" * len(results))
    for task in results[next(iter(results))][0]["tasks"]:
        cells = []
        for models in results.values():
            wins = sum(m["tasks"][task]["successes"] for m in models)
            episodes = sum(m["tasks"][task]["episodes"] for m in models)
            cells.append(f"{wins}/{episodes}")
        print(f"| {task} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
