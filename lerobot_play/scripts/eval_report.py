"""``lerobot-play eval-report --eval_info=EVAL_DIR/eval_info.json [--output_dir=DIR]``.

Reads a stock ``lerobot-eval`` ``eval_info.json`` and writes ``eval_report.md`` (per-task table: task name,
episodes, successes, success %, binomial interval, and the average over the tasks) and
``eval_report.png`` (bar chart with the intervals as error bars) into ``--output_dir`` (default: the
directory of ``eval_info.json``).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import draccus

from lerobot_play.eval_report import INTERVALS, write_report


@dataclass
class EvalReportConfig:
    """Flags of ``lerobot-play eval-report``.

    Args:
        eval_info: path of the ``eval_info.json`` written by ``lerobot-eval --output_dir=EVAL_DIR``.
        output_dir: where to write ``eval_report.md`` and ``eval_report.png`` (default: next to eval_info).
        interval: binomial interval, ``wilson`` or ``clopper_pearson``.
        confidence: confidence level of the intervals, in (0, 1).
    """

    eval_info: Path | None = None
    output_dir: Path | None = None
    interval: str = "wilson"
    confidence: float = 0.95

    def __post_init__(self) -> None:
        if self.eval_info is None:
            raise ValueError("--eval_info is required: the eval_info.json written by lerobot-eval")
        if not Path(self.eval_info).is_file():
            raise ValueError(
                f"--eval_info={self.eval_info}: no such file (expected lerobot-eval's eval_info.json)"
            )
        if self.interval not in INTERVALS:
            raise ValueError(f"--interval must be one of {INTERVALS}, got {self.interval!r}")
        if not 0 < self.confidence < 1:
            raise ValueError(f"--confidence must be in (0, 1), got {self.confidence}")


def main(argv: list[str]) -> None:
    try:
        cfg = draccus.parse(config_class=EvalReportConfig, args=argv)
    except draccus.utils.ParsingError as err:  # draccus wraps our ValueError: show its message, not a trace
        sys.exit(f"lerobot-play eval-report: {err.__cause__ or err}")
    md_path, png_path = write_report(cfg.eval_info, cfg.output_dir, cfg.interval, cfg.confidence)
    print(md_path.read_text())
    print(f"wrote {md_path} and {png_path}")
