"""``lerobot-play make-suite [--output=PATH.npz] [--n_per_task=50] [--seed=100000] [--tasks=all]``.

Generates the held-out evaluation suite (see :mod:`lerobot_play.envs.playroom.suite`): for every task,
``n_per_task`` start states whose scripted solver run succeeded, each with the goal state of that run.
Writes ``PATH.npz`` and the manifest ``PATH.json``. The shipped suite was made with the defaults and
``--output=lerobot_play/envs/playroom/suite/suite_v1.npz``.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import draccus


@dataclass
class MakeSuiteConfig:
    """Flags of ``lerobot-play make-suite``.

    Args:
        output: the ``.npz`` file to write (its ``.json`` manifest goes next to it).
        n_per_task: instances per task (successful solver runs).
        seed: base seed; task i uses seeds ``seed + i * 1000 + k``.
        tasks: ``all`` or a comma-separated list of task names.
        version: the suite version recorded in the manifest.
        max_attempts: starts tried per task before giving up (default ``2 * n_per_task + 10``).
    """

    output: Path = Path("outputs/suite/suite_v1.npz")
    n_per_task: int = 50
    seed: int = 100_000
    tasks: str = "all"
    version: str = "v1"
    max_attempts: int | None = None

    def __post_init__(self) -> None:
        if Path(self.output).suffix != ".npz":
            raise ValueError(f"output: expected a path ending in .npz, got {str(self.output)!r}")
        if self.n_per_task < 1:
            raise ValueError(f"n_per_task: expected >= 1, got {self.n_per_task}")
        if self.seed < 0:
            raise ValueError(f"seed: expected >= 0, got {self.seed}")


def main(argv: list[str] | None = None) -> None:
    cfg = draccus.parse(config_class=MakeSuiteConfig, args=sys.argv[1:] if argv is None else argv)
    from tqdm import tqdm

    from lerobot_play.envs.playroom.config import parse_tasks
    from lerobot_play.envs.playroom.suite import generate_suite, save_suite

    tasks = parse_tasks(cfg.tasks)
    with tqdm(total=cfg.n_per_task * len(tasks), desc="make-suite", unit="instance") as bar:
        instances, skipped = generate_suite(
            cfg.n_per_task, seed=cfg.seed, tasks=tasks, max_attempts=cfg.max_attempts, progress=bar.update
        )
    npz, manifest = save_suite(instances, skipped, cfg.output, cfg.version, cfg.seed)
    n_skipped = sum(len(v) for v in skipped.values())
    print(
        f"wrote {npz} ({npz.stat().st_size / 1024:.0f} KiB) and {manifest}: "
        f"{sum(len(v) for v in instances.values())} instances, {n_skipped} failed starts skipped"
    )


if __name__ == "__main__":
    main()
