"""Every LMP is evaluated on each suite of ``eval.suites``: the config field, the stage graph, resume and the
plan."""

from dataclasses import replace
from pathlib import Path

import pytest

from lerobot_play.envs.playroom.config import SUITE_VERSIONS
from lerobot_play.pipeline.config import EvalStageConfig, PipelineConfig
from lerobot_play.pipeline.costs import estimate_s
from lerobot_play.pipeline.runner import plan_decisions
from lerobot_play.pipeline.stages import build_stages
from lerobot_play.pipeline.state import Decision, mark_complete, mark_started
from lerobot_play.scripts.pipeline import main, parse, run

CONFIGS = Path(__file__).resolve().parents[2] / "configs" / "pipeline"
TWO = ["neutral", "play"]


def _two_suites(cfg: PipelineConfig) -> PipelineConfig:
    return replace(cfg, eval=replace(cfg.eval, suites=TWO))


def test_suites_of_the_shipped_configs():
    assert PipelineConfig().eval.suites == ["neutral"]  # the demo: one suite keeps it a few minutes
    for name in ("cpu", "paper"):
        assert parse([f"--config_path={CONFIGS / f'{name}.json'}"]).eval.suites == TWO
    assert parse(["--eval.suites=[play]"]).eval.suites == ["play"]


@pytest.mark.parametrize("suites", [["nope"], [], ["play", "play"], ["none"]])
def test_bad_suites_are_one_line_naming_field_value_and_allowed_names(suites):
    with pytest.raises(ValueError) as err:
        EvalStageConfig(suites=suites)
    message = str(err.value)
    assert message.startswith("eval.suites: ") and "\n" not in message
    assert str(suites) in message and str(list(SUITE_VERSIONS)) in message


def test_bad_suite_on_the_command_line_exits_with_that_line(capsys):
    with pytest.raises(SystemExit) as err:
        main(["--eval.suites=[neutral,nope]", "--dry_run=true"])
    assert str(err.value) == (
        f"lerobot-play pipeline: eval.suites: expected a non-empty list of distinct names from "
        f"{list(SUITE_VERSIONS)}, got ['neutral', 'nope']"
    )


def test_one_eval_and_one_eval_report_per_lmp_and_suite(tmp_path):
    cfg = parse([f"--config_path={CONFIGS / 'cpu.json'}", f"--output_dir={tmp_path}"])
    stages, conditions = build_stages(cfg, tmp_path)
    by_name = {s.name: s for s in stages}
    trains = [s for s in stages if s.group == "train_lmp"]
    assert len(trains) == len(conditions) * len(cfg.lmp.seeds) == 15
    assert len([s for s in stages if s.group == "eval"]) == 2 * len(trains)
    for cond in conditions:
        for seed in cfg.lmp.seeds:
            neutral = by_name[f"eval_{cond.slug}_seed{seed}_neutral"]
            play = by_name[f"eval_{cond.slug}_seed{seed}_play"]
            assert neutral.deps == play.deps == [f"train_lmp_{cond.slug}_seed{seed}"]
            # the env's default suite: no --env.suite flag, the folder eval/<condition>/seed<k>
            assert neutral.output == tmp_path / "eval" / cond.slug / f"seed{seed}"
            assert play.output == tmp_path / "eval" / cond.slug / f"seed{seed}_play"
            assert not [a for a in neutral.command if a.startswith("--env.suite")]
            assert [a for a in play.command if a.startswith("--env.suite")] == ["--env.suite=play"]
            other = [a for a in play.command if a != "--env.suite=play" and not a.startswith("--output_dir=")]
            assert other == [a for a in neutral.command if not a.startswith("--output_dir=")]
            for suite, ev in (("neutral", neutral), ("play", play)):
                report = by_name[f"eval_report_{cond.slug}_seed{seed}_{suite}"]
                assert report.deps == [ev.name] and report.output == ev.output / "eval_report.md"
                assert report.name in by_name["analyses"].deps
            assert neutral.fingerprint != play.fingerprint


def test_adding_a_suite_to_a_finished_run_runs_only_the_new_evals(tmp_path):
    """A run finished on the neutral suite keeps its evals: their folders and fingerprints do not change."""
    one = PipelineConfig()
    for stage in build_stages(one, tmp_path)[0]:  # as after a finished run
        stage.output.mkdir(parents=True, exist_ok=True)
        mark_started(stage.output, stage.fingerprint, {})
        mark_complete(stage.output, stage.fingerprint, 1.0)
    stages, _ = build_stages(_two_suites(one), tmp_path)
    decisions = plan_decisions(stages, tmp_path, [])
    redone = {name for name, d in decisions.items() if d is not Decision.SKIP}
    new = {s.name for s in stages if s.group in ("eval", "eval_report") and s.name.endswith("_play")}
    assert len(new) == 6 and redone == new | {"analyses", "report"}


def test_the_plan_lists_and_counts_every_suite(tmp_path):
    lines: list[str] = []
    cfg = replace(_two_suites(PipelineConfig()), output_dir=str(tmp_path), dry_run=True)
    runner = run(cfg, say=lines.append)
    planned = {line.split()[0] for line in lines[1:]}
    assert {"eval_human_seed0_neutral", "eval_human_seed0_play", "eval_report_human_seed0_play"} <= planned
    evals = [s for s in runner.stages if s.group == "eval"]
    assert len(evals) == 6 and all(
        runner.estimates[s.name] == estimate_s("eval", cfg, s.command) for s in evals
    )
    one = run(replace(cfg, eval=replace(cfg.eval, suites=["neutral"])), say=lambda _line: None)
    eval_s = {r: sum(v for n, v in r.estimates.items() if n.startswith("eval_human")) for r in (runner, one)}
    assert eval_s[runner] == pytest.approx(2 * eval_s[one])


def test_only_keeps_a_condition_when_every_suite_of_every_seed_is_selected(tmp_path):
    cfg = parse([f"--config_path={CONFIGS / 'cpu.json'}", f"--output_dir={tmp_path}"])
    cfg.only = ["*cloned_2h_60s*"]
    assert [c.name for c in build_stages(cfg, tmp_path)[1]] == ["human+cloned 2h"]
    cfg.only = ["eval_report_*_neutral"]  # the play evals are not selected: no condition is complete
    stages, conditions = build_stages(cfg, tmp_path)
    assert conditions == [] and not [s for s in stages if s.name.endswith("_play")]
