"""Every LMP is evaluated on each suite of ``eval.suites``: the config field, the stage graph, resume, the
plan, and success.json / report.md with two suites (from hand-written eval JSON files)."""

import json
import re
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

import pytest

from lerobot_play.envs.playroom.config import SUITE_VERSIONS
from lerobot_play.pipeline.config import EvalStageConfig, PipelineConfig
from lerobot_play.pipeline.costs import estimate_s
from lerobot_play.pipeline.results import write_analyses
from lerobot_play.pipeline.runner import plan_decisions
from lerobot_play.pipeline.stages import build_stages, eval_dir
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


def _eval_info(successes: dict[str, list[bool]]) -> dict:
    """The part of stock lerobot-eval's eval_info.json that the analyses read."""
    return {
        "per_task": [
            {"task_group": task, "task_id": 0, "metrics": {"successes": s}} for task, s in successes.items()
        ]
    }


# successes of knock / sweep (4 episodes each) per condition, seed and suite
SUCCESSES = {
    ("human", 0, "neutral"): ([1, 1, 0, 0], [1, 0, 0, 0]),  # 37.5 %
    ("human", 1, "neutral"): ([1, 1, 1, 0], [1, 0, 0, 0]),  # 50.0 %
    ("human", 0, "play"): ([1, 0, 0, 0], [0, 0, 0, 0]),  # 12.5 %
    ("human", 1, "play"): ([1, 1, 0, 0], [0, 0, 0, 0]),  # 25.0 %
    ("human_cloned_0.05h_30s", 0, "neutral"): ([1, 1, 1, 1], [1, 1, 0, 0]),  # 75.0 %
    ("human_cloned_0.05h_30s", 1, "neutral"): ([1, 1, 1, 1], [1, 1, 1, 1]),  # 100.0 %
    ("human_cloned_0.05h_30s", 0, "play"): ([0, 0, 0, 0], [0, 0, 0, 0]),  # 0.0 %
    ("human_cloned_0.05h_30s", 1, "play"): ([1, 1, 0, 0], [0, 0, 0, 0]),  # 25.0 %
}
MEANS = {  # (mean, std over the seeds) of the 18-task score (here: 2 tasks)
    ("human", "neutral"): (43.75, 8.84),
    ("human", "play"): (18.75, 8.84),
    ("human_cloned_0.05h_30s", "neutral"): (87.5, 17.68),
    ("human_cloned_0.05h_30s", "play"): (12.5, 17.68),
}


@pytest.fixture
def two_suite_run(tmp_path):
    """success.json and report.md of two conditions x 2 seeds x 2 suites, from hand-written eval JSON."""
    cfg = replace(
        _two_suites(PipelineConfig(output_dir=str(tmp_path))),
        play=replace(PipelineConfig().play, random=False),
        lmp=replace(PipelineConfig().lmp, seeds=[0, 1]),
    )
    stages, conditions = build_stages(cfg, tmp_path)
    for (slug, seed, suite), (knock, sweep) in SUCCESSES.items():
        folder = eval_dir(tmp_path, slug, seed, suite)
        folder.mkdir(parents=True)
        info = _eval_info({"knock": [bool(x) for x in knock], "sweep": [bool(x) for x in sweep]})
        (folder / "eval_info.json").write_text(json.dumps(info))
    analyses = tmp_path / "analyses"
    success = write_analyses(conditions, cfg, tmp_path, analyses / "success.json")
    coverage = [{"source": "human", "hours": [0.0, 0.025], "cells": [1, 9], "new_cells": 9,
                 "new_cells_per_hour": 360.0}]  # fmt: skip
    (analyses / "coverage.json").write_text(json.dumps(coverage))
    from lerobot_play.pipeline.report import write_report

    runner = SimpleNamespace(cfg=cfg, out=tmp_path, stages=[s for s in stages if s.group == "eval"])
    write_report(runner, tmp_path / "report.md")
    return success, (tmp_path / "report.md").read_text(), tmp_path


def test_success_json_has_each_suite_of_each_condition(two_suite_run):
    success, _, out = two_suite_run
    assert success == json.loads((out / "analyses" / "success.json").read_text())
    assert success["suites"] == TWO and success["seeds"] == [0, 1]
    assert [c["slug"] for c in success["conditions"]] == ["human", "human_cloned_0.05h_30s"]
    for c in success["conditions"]:
        assert list(c["suites"]) == TWO
        for suite, result in c["suites"].items():
            mean, std = MEANS[(c["slug"], suite)]
            assert (result["mean"], result["std"]) == (pytest.approx(mean), pytest.approx(std, abs=0.01))
            assert list(result["seeds"]) == ["0", "1"]
            assert result["seeds"]["0"]["eval_info"] == str(
                eval_dir(out, c["slug"], 0, suite) / "eval_info.json"
            )
    play = success["conditions"][0]["suites"]["play"]["per_task"]
    assert play == {"knock": pytest.approx(37.5), "sweep": pytest.approx(0.0)}
    assert (out / "analyses" / "success_vs_hours.png").read_bytes()[:4] == b"\x89PNG"


def _section(report: str, start: str, end: str) -> str:
    return report[report.index(start) : report.index(end)]


def test_report_shows_each_suite(two_suite_run):
    _, report, _ = two_suite_run
    assert "on the held-out instances of each suite: `neutral`, `play`." in report
    results = _section(report, "## 18-task success", "## Paper vs this run")
    assert "| human | - | 0 | 2 | 43.8 +- 8.8 | 18.8 +- 8.8 |" in results  # both suites side by side
    assert "| human+cloned 0.05h | cloned | 0.05 | 2 | 87.5 +- 17.7 | 12.5 +- 17.7 |" in results
    neutral = _section(
        results, "### `neutral` suite (`--env.suite=neutral`, instances `suite_v1`)", "### `play`"
    )
    play = results[results.index("### `play` suite (`--env.suite=play`, instances `suite_play_v1`)") :]
    assert "| human | - | 0 | 2 | 43.8 +- 8.8 | 0: 37.5, 1: 50.0 |" in neutral
    assert "| human | - | 0 | 2 | 18.8 +- 8.8 | 0: 12.5, 1: 25.0 |" in play
    assert re.search(r"^\| knock \| 62 \| 100 \|$", neutral, re.M)  # per task, mean over seeds
    assert re.search(r"^\| knock \| 38 \| 25 \|$", play, re.M)
    assert re.search(r"^\| sweep \| 0 \| 0 \|$", play, re.M)
    paper = _section(report, "## Paper vs this run", "## Coverage")
    assert "| this run, `neutral` suite | this run, `play` suite |" in paper
    assert "| human only | 65.6 +- 1.2 % | 43.8 +- 8.8 % | 18.8 +- 8.8 % |" in paper
    assert "| + cloned (0.05 h here) | 74.6 +- 1.3 % (+10 h) | 87.5 +- 17.7 % | 12.5 +- 17.7 % |" in paper
    assert "sweeps: off in this config" in report


def test_sweep_tables_come_once_per_suite():
    from lerobot_play.pipeline.report import _variant_sections

    def cond(name, variant, generator, scores):
        result = {
            suite: {
                "seeds": {
                    "0": {"success": score, "tasks": {"knock": {"episodes": 10, "successes": score // 10}}}
                },
                "mean": float(score),
                "std": 0.0,
            }
            for suite, score in zip(TWO, scores, strict=True)
        }
        return {"name": name, "added": "cloned", "hours": 2.0, "variant": variant, "generator": generator,
                "suites": result}  # fmt: skip

    success = {
        "suites": TWO,
        "paper": {"capacity": {"2x2048": 74.6}},
        "conditions": [
            cond("human+cloned 2h", "", "cloned_2h_60s", [40, 20]),
            cond("human+cloned 2h [episode 20s]", "episode 20s", "cloned_2h_20s", [50, 30]),
        ],
    }
    coverage = [{"source": "cloned (cloned_2h_20s)", "new_cells_per_hour": 7.0}]
    lines = _variant_sections(success, coverage)
    headings = [i for i, line in enumerate(lines) if line.startswith("### ")]
    assert [lines[i].split()[1] for i in headings] == ["`neutral`", "`play`"]
    neutral, play = lines[headings[0] : headings[1]], lines[headings[1] :]
    assert any(line.startswith("| shipped | human+cloned 2h | 1 | 40.0 +- 0.0 |") for line in neutral)
    assert any(
        line.startswith("| episode 20s | human+cloned 2h [episode 20s] | 1 | 30.0 +- 0.0 |") for line in play
    )
    assert sum("Paper, Play-BC capacity" in line for line in lines) == 2
