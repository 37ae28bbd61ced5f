"""``lerobot-play eval-report --eval_info=EVAL_DIR/eval_info.json [--output_dir=DIR]``.

Reads a stock ``lerobot-eval`` ``eval_info.json`` and writes ``eval_report.md`` (per-task table: task name,
episodes, successes, success %, binomial interval, and the average over the tasks) and
``eval_report.png`` (bar chart with the intervals as error bars) into ``--output_dir`` (default: the
directory of ``eval_info.json``). Chain tasks (``chain_N``) get a second table with the share of subtasks
done.

Sweep (e.g. the end-effector perturbation protocol, one ``lerobot-eval`` run per value)::

    lerobot-play eval-report --sweep_values=[0,0.1,0.2,0.3,0.4] \
        --sweep_eval_infos=[E0/eval_info.json,E1/eval_info.json,...] --output_dir=DIR

writes ``DIR/sweep_report.md`` and ``DIR/sweep_report.png`` (task-average success per value).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import draccus

from lerobot_play.analysis.success import INTERVALS, write_report, write_sweep_report


@dataclass
class EvalReportConfig:
    """Flags of ``lerobot-play eval-report``.

    Args:
        eval_info: path of the ``eval_info.json`` written by ``lerobot-eval --output_dir=EVAL_DIR``.
        output_dir: where to write ``eval_report.md`` and ``eval_report.png`` (default: next to eval_info).
        interval: binomial interval, ``wilson`` or ``clopper_pearson``.
        confidence: confidence level of the intervals, in (0, 1).
        sweep_values: swept setting of each run (e.g. ``ee_perturbation_m`` 0, 0.1, ..., 0.4); with
            ``sweep_eval_infos`` (same length) this writes a sweep report instead of a per-task one.
        sweep_eval_infos: the runs' ``eval_info.json`` files, in the order of ``sweep_values``.
        sweep_label: name of the swept setting in the report.
    """

    eval_info: Path | None = None
    output_dir: Path | None = None
    interval: str = "wilson"
    confidence: float = 0.95
    sweep_values: list[float] | None = None
    sweep_eval_infos: list[Path] | None = None
    sweep_label: str = "ee_perturbation_m"

    def __post_init__(self) -> None:
        if self.sweep_values is not None or self.sweep_eval_infos is not None:
            values, infos = self.sweep_values or [], self.sweep_eval_infos or []
            if not values or len(values) != len(infos):
                raise ValueError(
                    f"--sweep_values ({len(values)}) and --sweep_eval_infos ({len(infos)}): expected two "
                    "non-empty lists of the same length"
                )
            missing = [str(p) for p in infos if not Path(p).is_file()]
            if missing:
                raise ValueError(f"--sweep_eval_infos: no such file(s) {missing}")
            if self.output_dir is None:
                raise ValueError("--output_dir is required with --sweep_values")
        elif self.eval_info is None:
            raise ValueError("--eval_info is required: the eval_info.json written by lerobot-eval")
        elif not Path(self.eval_info).is_file():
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
    if cfg.sweep_values is not None:
        if cfg.sweep_eval_infos is None or cfg.output_dir is None:  # EvalReportConfig.__post_init__ checks
            raise ValueError("--sweep_values needs --sweep_eval_infos and --output_dir")
        md_path, png_path = write_sweep_report(
            cfg.sweep_values,
            cfg.sweep_eval_infos,
            cfg.output_dir,
            cfg.interval,
            cfg.confidence,
            cfg.sweep_label,
        )
        print(md_path.read_text())
        print(f"wrote {md_path} and {png_path}")
        return
    if cfg.eval_info is None:  # EvalReportConfig.__post_init__ checks
        raise ValueError("--eval_info is required: the eval_info.json written by lerobot-eval")
    md_path, png_path = write_report(cfg.eval_info, cfg.output_dir, cfg.interval, cfg.confidence)
    print(md_path.read_text())
    print(f"wrote {md_path} and {png_path}")
