"""Copy a finished `cpu` pipeline run into this folder: the report, commands, config, eval JSON and plots,
the analyses and the training losses; no datasets or checkpoints.

Absolute paths are rewritten: the run's folder to ``$OUT``, the repository to ``.`` (so the commands read as
they would be typed from the repository root). The per-model training losses come from the
``lerobot-train`` logs (every ``log_freq`` steps; the Gaussian head's NLL can be negative).

Usage, from the repository root: ``.venv/bin/python results/cpu/collect.py RUN_DIR [INTO]`` (INTO: this folder
unless given, e.g. a sub-folder for a sweep run).
"""

from __future__ import annotations

import csv
import re
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
TEXT_FILES = ("report.md", "commands.sh", "pipeline_config.json")
EVAL_FILES = ("eval_info.json", "eval_report.md", "eval_report.png")
LOG_LINE = re.compile(r"ot_train\.py:\d+ step:\S+ .*? loss:(-?[0-9.]+)")
LOG_FREQ = 100
"""The pipeline's ``--log_freq``: LeRobot logs the step rounded (``step:1K``), so the n-th line is step n x 100."""


def rewrite(text: str, run: Path) -> str:
    """``text`` with the run folder as ``$OUT`` and the repository's paths relative to its root."""
    text = text.replace(str(run), "$OUT")
    text = text.replace(f"{REPO}/.venv/bin/", "").replace(f"{REPO}/", "")
    return text


def losses(log: Path) -> list[tuple[int, float]]:
    """(step, loss) of every logged training step in a ``lerobot-train`` log.

    The pipeline appends each attempt to the stage's log after a ``$ <command>`` line: the losses are the
    last attempt that started from scratch (not ``--resume=true``) and the resumed attempts after it.
    """
    found: list[str] = []
    for attempt in re.split(r"^\$ ", log.read_text(errors="replace"), flags=re.M):
        if attempt and "--resume=true" not in attempt.splitlines()[0]:
            found = []
        found += LOG_LINE.findall(attempt)
    return [((i + 1) * LOG_FREQ, float(loss)) for i, loss in enumerate(found)]


def main(run: Path, into: Path = HERE) -> None:
    if not (run / "report.md").is_file():
        raise SystemExit(f"run={run}: no report.md there; expected a finished pipeline run's folder")
    if f"--log_freq={LOG_FREQ} " not in (run / "commands.sh").read_text():
        raise SystemExit(f"run={run}: its training commands do not log every {LOG_FREQ} steps")
    into.mkdir(parents=True, exist_ok=True)
    for name in TEXT_FILES:
        (into / name).write_text(rewrite((run / name).read_text(), run))
    for sub in ("eval", "analyses"):
        shutil.rmtree(into / sub, ignore_errors=True)
    for info in sorted((run / "eval").glob("*/seed*/eval_info.json")):
        dst = into / info.parent.relative_to(run)
        dst.mkdir(parents=True)
        for name in EVAL_FILES:
            if (info.parent / name).is_file():
                shutil.copy2(info.parent / name, dst / name)
    shutil.copytree(run / "analyses", into / "analyses", ignore=shutil.ignore_patterns("*.stage.json"))
    with (into / "training_loss.csv").open("w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["model", "step", "loss"])
        for log in sorted((run / "models").rglob("*.log")):
            model = log.relative_to(run / "models").with_suffix("").as_posix()
            for step, loss in losses(log):
                out.writerow([model, step, loss])
    print(f"collected {run} into {into}")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        raise SystemExit(__doc__)
    main(Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve() if len(sys.argv) == 3 else HERE)
