"""Argument parsing shared by the commands that take play datasets as positional roots."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Protocol

from lerobot_play.scripts.flags import parse_flags


class DatasetsConfig(Protocol):
    """A command config with a ``datasets`` field (dataset roots given as a flag)."""

    datasets: list[str]


def parse_dataset_command[C: DatasetsConfig](
    command: str, config_class: type[C], argv: list[str]
) -> tuple[C, list[Path]]:
    """``(config, dataset roots)`` from positional roots, ``--datasets=[...]`` and ``--key=value`` flags.

    Exits with a message naming ``lerobot-play <command>`` on bad flags, no roots, or a root that is not a
    LeRobotDataset. ``config_class`` must have a ``datasets`` field.
    """
    positional = [a for a in argv if not a.startswith("--")]
    flags = [a for a in argv if a.startswith("--")]
    cfg = parse_flags(command, config_class, flags)
    roots = [Path(p) for p in [*positional, *cfg.datasets]]
    if not roots:
        sys.exit(
            f"lerobot-play {command}: expected at least one dataset root (positional or --datasets=[...])"
        )
    for root in roots:
        if not (root / "meta" / "info.json").is_file():
            sys.exit(f"lerobot-play {command}: {root}: not a LeRobotDataset root (no meta/info.json)")
    return cfg, roots
