"""``lerobot-play coverage DATASET... [--datasets=[...]] [--output=coverage.png] [--json=coverage.json]``.

State-space coverage of play data (the paper's figure), on any LeRobotDataset with
``observation.environment_state``: the 11 env dims quantised into 10 bins each (8 equal bins between the
human data's min and max, plus one below and one above), the cumulative number of unique cells against
hours of data (human first, then each other source on top of the human data), and each source's new cells
per hour; :mod:`lerobot_play.analysis.coverage` computes and draws it. Frames are split by their ``source``
column; the human frames come from the first dataset that has any (later datasets' human frames are the
same play, e.g. in a merged human + cloned dataset, and are not counted twice). Writes a PNG (curves +
rates) and a JSON report, and prints a table.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

from lerobot_play.analysis.coverage import coverage_report, format_table, rate_path
from lerobot_play.scripts.dataset_args import parse_dataset_command


@dataclass
class CoverageConfig:
    """Flags of ``lerobot-play coverage`` (datasets may also be given as positional arguments).

    Args:
        datasets: LeRobotDataset roots (``data/``, ``meta/``); with the positional ones, in order.
        output: the PNG to write (``<stem>_rate.png`` gets the new-cells-per-hour bars).
        json: the JSON report (default: the PNG's path with ``.json``).
    """

    datasets: list[str] = field(default_factory=list)
    output: str = "coverage.png"
    json: str = ""


def main(argv: list[str]) -> None:
    """Parse positional dataset roots and ``--key=value`` flags; write and print the coverage report."""
    cfg, roots = parse_dataset_command("coverage", CoverageConfig, argv)
    png = Path(cfg.output)
    json_path = Path(cfg.json) if cfg.json else png.with_suffix(".json")
    try:
        curves = coverage_report(roots, png, json_path)
    except ValueError as err:
        sys.exit(f"lerobot-play coverage: {err}")
    print(format_table(curves))
    print(f"wrote {png}, {rate_path(png)} and {json_path}")
