"""``lerobot-play pipeline [--config_path=configs/pipeline/<name>.json] [--output_dir=...] [--key=value ...]``.

Algorithm 1 end to end: human play -> Play-BC -> cloned play (+ random exploration) -> merged datasets per
condition -> LMP per condition x seed -> 18-task eval -> eval reports -> analyses -> ``report.md``. With no
flags it runs the ``demo`` config (a few minutes on a laptop CPU). Each stage runs the stock LeRobot CLI
or our console command as a subprocess (or, for merges and reports, the function that CLI calls), and
its command is printed so it can be run by hand. Complete stages whose fingerprint matches are skipped;
an interrupted run resumes. ``--dry_run=true`` prints the plan with expected times. See
``docs/pipeline.md``.
"""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

import draccus
import yaml

CONFIG_PATH_FLAG = "--config_path="
COMMANDS_FILE = "commands.sh"
"""Every stage's command, in run order, in the results folder."""


def parse(argv: list[str]):
    """``PipelineConfig`` from an optional ``--config_path=`` override file and ``--key=value`` flags.

    Raises:
        ValueError: for a missing config file or an invalid value (naming the field).
    """
    from lerobot_play.pipeline.config import PipelineConfig, resolve_config_file

    paths = [a[len(CONFIG_PATH_FLAG) :] for a in argv if a.startswith(CONFIG_PATH_FLAG)]
    rest = [a for a in argv if not a.startswith(CONFIG_PATH_FLAG)]
    if len(paths) > 1:
        raise ValueError(f"--config_path given {len(paths)} times: {paths}")
    config_path = resolve_config_file(paths[0]) if paths else None
    try:
        return draccus.parse(config_class=PipelineConfig, config_path=config_path, args=rest)
    except draccus.utils.ParsingError as err:
        raise ValueError(str(err.__cause__ or err)) from err
    except yaml.YAMLError as err:  # a list flag's value is YAML: '*' starts an alias unless quoted
        raise ValueError(
            f"{err}\nA list flag's value is parsed as YAML; quote globs, e.g. --only='[\"*_20s*\"]'"
        ) from err


def run(cfg, say=print):
    """Build the stage graph of ``cfg``, write the config and the commands, then run (or only plan).

    Returns:
        The :class:`~lerobot_play.pipeline.runner.Runner` (its stages, conditions and timings).
    """
    import shlex

    from lerobot_play.pipeline.costs import estimate_s
    from lerobot_play.pipeline.runner import Runner, _fmt, plan_decisions
    from lerobot_play.pipeline.schedule import makespan_s
    from lerobot_play.pipeline.stages import build_stages

    out = Path(cfg.output_dir).resolve()
    stages, conditions = build_stages(cfg, out)
    runner = Runner(cfg, out, stages, conditions, say=say)
    out.mkdir(parents=True, exist_ok=True)
    (out / "pipeline_config.json").write_text(json.dumps(dataclasses.asdict(cfg), indent=1))
    script = [
        "#!/usr/bin/env bash",
        "# every stage of this pipeline run, in order (the pipeline skips complete ones)",
    ]
    script += [f"# {s.name} ({s.kind})\n{shlex.join(s.command)}" for s in stages]
    (out / COMMANDS_FILE).write_text("\n".join(script) + "\n")
    decisions = plan_decisions(stages, out, cfg.force)
    skipped = [s.name for s in stages if decisions[s.name].value == "skip"]
    total = sum(runner.estimates[s.name] for s in stages if s.name not in skipped)
    wall = makespan_s(stages, runner.estimates, cfg.jobs, runner.priority, done=skipped)
    say(
        f"pipeline {cfg.name!r}: {len(stages)} stages, {len(conditions)} conditions x {len(cfg.lmp.seeds)} seed(s) "
        f"-> {out}; expected {_fmt(wall)} on {cfg.jobs} job(s) ({_fmt(total)} of stage time); "
        f"commands: {out / COMMANDS_FILE}"
    )
    if cfg.dry_run:
        for s in stages:
            say(f"  {s.name:<44} {decisions[s.name].value:<6} ~{_fmt(estimate_s(s.group, cfg, s.command))}")
        return runner
    runner.run()
    say(f"report: {out / 'report.md'}")
    return runner


def main(argv: list[str]) -> None:
    """Parse the flags and run the pipeline; errors are one line naming the stage or field."""
    import logging

    from lerobot_play.pipeline.runner import StageError

    logging.getLogger("lerobot.utils.import_utils").setLevel(logging.ERROR)  # torchcodec/FFmpeg noise
    try:
        cfg = parse(argv)
    except ValueError as err:
        sys.exit(f"lerobot-play pipeline: {err}")
    try:
        run(cfg, say=lambda line: print(line, flush=True))
    except (StageError, ValueError) as err:
        sys.exit(f"lerobot-play pipeline: {err}")
