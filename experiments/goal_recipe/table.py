"""Per-task success table over seeds, from the eval_info.json files that ``run.sh`` wrote.

    python experiments/goal_recipe/table.py OUT [OUT ...] [--policies=lmp,gcbc]

For every OUT (one amount of play), policy and protocol: success per task (mean over seeds, in %) and the
18-task mean +- std over seeds, with the seeds found.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from lerobot_play.analysis.success import load_eval_info, seed_summary, task_average

PROTOCOLS = ("neutral", "play")


def runs(out: Path, policy: str, protocol: str) -> dict[int, list]:
    found = {}
    for path in sorted(out.glob(f"eval_{policy}_{protocol}_seed*/eval_info.json")):
        seed = path.parent.name.rsplit("seed", 1)[1]
        if seed.isdigit():  # eval_..._seedN only (not variants such as seedN_mean)
            found[int(seed)] = load_eval_info(path)
    return found


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", type=Path, nargs="+")
    p.add_argument("--policies", default="lmp,gcbc")
    args = p.parse_args()
    for out in args.out:
        for policy in args.policies.split(","):
            columns = {proto: runs(out, policy, proto) for proto in PROTOCOLS}
            if not any(columns.values()):
                continue
            print(f"\n### {out.name}: {policy}\n")
            print(
                "| task | "
                + " | ".join(f"{proto} (seeds {sorted(c)})" for proto, c in columns.items())
                + " |"
            )
            print("|---|" + "---|" * len(PROTOCOLS))
            names = next(r for c in columns.values() for r in c.values())
            for i, task in enumerate(names):
                cells = []
                for c in columns.values():
                    rates = [100 * results[i].rate for results in c.values()]
                    cells.append(f"{sum(rates) / len(rates):.0f}" if rates else "-")
                print(f"| {task.name} | " + " | ".join(cells) + " |")
            cells = []
            for c in columns.values():
                if not c:
                    cells.append("-")
                    continue
                mean, std = seed_summary([100 * task_average(results) for results in c.values()])
                cells.append(f"**{mean:.1f} +- {std:.1f} %**")
            print("| **18-task mean** | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
