"""``lerobot-play make-suite [--protocol=neutral|play] [--output=PATH.npz] [--n_per_task=50] [--seed=S]``.

Generates a held-out evaluation suite: for every task, ``n_per_task`` start states whose scripted solver run
succeeded, each with the goal state of that run. ``--protocol=neutral`` (MCIL's: the arm at home in a
sampled scene, :mod:`lerobot_play.envs.playroom.suite`; default seed 100000) or ``--protocol=play`` (LfP's:
starts captured in held-out scripted play at task-attempt starts, :mod:`lerobot_play.envs.playroom.play_suite`;
default seed 200000). Writes ``PATH.npz`` and the manifest ``PATH.json``. The shipped suites were made with
the defaults and ``--output=lerobot_play/envs/playroom/suite/suite_v1.npz`` (neutral) and
``.../suite_play_v1.npz`` (play).

``lerobot-play make-suite --convert=PATH.npz`` instead converts an existing suite or chains file (and its
``.json`` manifest) in place from the ``playroom-obs-v1`` end-effector angles to the current observation
convention (:func:`lerobot_play.envs.playroom.suite.convert_suite_file`); it generates nothing.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path

import draccus


@dataclass
class MakeSuiteConfig:
    """Flags of ``lerobot-play make-suite``.

    Args:
        protocol: ``neutral`` (arm at home) or ``play`` (starts from held-out play).
        output: the ``.npz`` file to write (its ``.json`` manifest goes next to it).
        n_per_task: instances per task (successful solver runs).
        seed: base seed (None: 100000 for neutral, 200000 for play). Neutral: task i uses the seeds
            ``seed + i * 1000 + k``; play: chunk c of play is recorded with the seed ``seed + c``.
        tasks: ``all`` or a comma-separated list of task names.
        version: the suite version recorded in the manifest.
        max_attempts: neutral: starts tried per task before giving up (default ``2 * n_per_task + 10``).
        max_minutes: play: minutes of play recorded before giving up.
        baselines: run a still arm and random actions on every instance and record their success per task
            in the manifest; the command fails if a still arm solves any instance (a broken suite).
        convert: an existing ``suite_*.npz`` or ``chains_*.npz`` to convert in place to the current
            observation convention (``features.OBS_CONVENTION_VERSION``) instead of generating a suite.
    """

    protocol: str = "neutral"
    output: Path = Path("outputs/suite/suite_v1.npz")
    n_per_task: int = 50
    seed: int | None = None
    tasks: str = "all"
    version: str = "v1"
    max_attempts: int | None = None
    max_minutes: float = 1_200.0
    baselines: bool = True
    convert: Path | None = None

    def __post_init__(self) -> None:
        from lerobot_play.envs.playroom.suite import PROTOCOLS

        if self.protocol not in PROTOCOLS:
            raise ValueError(f"protocol: expected one of {list(PROTOCOLS)}, got {self.protocol!r}")
        if self.seed is None:
            self.seed = 100_000 if self.protocol == "neutral" else 200_000
        if Path(self.output).suffix != ".npz":
            raise ValueError(f"output: expected a path ending in .npz, got {str(self.output)!r}")
        if self.n_per_task < 1:
            raise ValueError(f"n_per_task: expected >= 1, got {self.n_per_task}")
        if self.seed < 0:
            raise ValueError(f"seed: expected >= 0, got {self.seed}")


def main(argv: list[str] | None = None) -> None:
    cfg = draccus.parse(config_class=MakeSuiteConfig, args=sys.argv[1:] if argv is None else argv)
    if cfg.convert is not None:
        from lerobot_play.datasets.features import OBS_CONVENTION_VERSION
        from lerobot_play.envs.playroom.suite import convert_suite_file

        try:
            npz, manifest = convert_suite_file(cfg.convert)
        except (FileNotFoundError, ValueError) as err:
            sys.exit(f"make-suite: {err}")
        print(f"converted {npz} and {manifest} to {OBS_CONVENTION_VERSION}")
        return
    from tqdm import tqdm

    from lerobot_play.envs.playroom import play_suite, suite
    from lerobot_play.envs.playroom.config import parse_tasks

    tasks = parse_tasks(cfg.tasks)
    seed = cfg.seed
    if seed is None:  # MakeSuiteConfig.__post_init__ sets the protocol's default
        raise ValueError("seed: not set")
    with tqdm(total=cfg.n_per_task * len(tasks), desc=f"make-suite ({cfg.protocol})", unit="instance") as bar:
        if cfg.protocol == "neutral":
            instances, skipped = suite.generate_suite(
                cfg.n_per_task, seed=seed, tasks=tasks, max_attempts=cfg.max_attempts, progress=bar.update
            )
            generator = suite.GENERATOR_VERSION
        else:
            instances, skipped = play_suite.generate_play_suite(
                cfg.n_per_task, seed=seed, tasks=tasks, max_minutes=cfg.max_minutes, progress=bar.update
            )
            generator = play_suite.GENERATOR_VERSION
    baselines = None
    if cfg.baselines:
        from lerobot_play.envs.playroom.suite_baselines import suite_baselines

        baselines = suite_baselines(instances)
        solved_still = {task: rate for task, rate in baselines["still"].items() if rate > 0}
        if solved_still:
            sys.exit(f"make-suite: a still arm solves instances of {solved_still}: the suite is broken")
        print("random actions solve (per task): " + json.dumps(baselines["random"]))
    npz, manifest = suite.save_suite(
        instances,
        skipped,
        cfg.output,
        cfg.version,
        seed,
        protocol=cfg.protocol,
        generator_version=generator,
        baselines=baselines,
    )
    n_skipped = sum(len(v) for v in skipped.values())
    print(
        f"wrote {npz} ({npz.stat().st_size / 1024:.0f} KiB) and {manifest}: "
        f"{sum(len(v) for v in instances.values())} instances, {n_skipped} failed starts skipped"
    )


if __name__ == "__main__":
    main()
