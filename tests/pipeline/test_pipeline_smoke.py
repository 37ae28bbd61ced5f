"""The whole pipeline on a TINY config (real stages, stock CLIs as subprocesses), then a resumed re-run."""

import json
import re
import shutil
import time

import numpy as np
import pytest

from lerobot_play.pipeline.config import (
    EvalStageConfig,
    HumanPlayConfig,
    LMPStageConfig,
    PipelineConfig,
    PlayBCStageConfig,
    PlayGenerationConfig,
)
from lerobot_play.pipeline.state import Decision, read_state
from lerobot_play.scripts.pipeline import run

EVAL_TASKS = ("push_red", "open_drawer")
RESUME_BUDGET_S = 60.0
"""A re-run that skips every stage only imports and checks files."""


def tiny_config(out) -> PipelineConfig:
    """Fewer frames and steps than the demo: every stage runs, in about a minute on 2 cores."""
    return PipelineConfig(
        name="tiny",
        description="test config",
        output_dir=str(out),
        human=HumanPlayConfig(minutes=0.3, episode_seconds=6.0, seed=0),
        play_bc=PlayBCStageConfig(
            steps=4,
            batch_size=4,
            overrides=["--policy.decoder_num_layers=1", "--policy.decoder_hidden_size=16", "--num_workers=0"],
        ),
        play=PlayGenerationConfig(
            hours=[0.004], episode_seconds=4.8, random=False, num_envs=3, num_workers=1
        ),
        lmp=LMPStageConfig(
            steps=4,
            batch_size=4,
            overrides=[
                "--policy.latent_dim=4",
                "--policy.posterior_hidden_size=8",
                "--policy.prior_hidden_size=8",
                "--policy.prior_num_layers=1",
                "--policy.decoder_num_layers=1",
                "--policy.decoder_hidden_size=16",
                "--policy.num_mixture_components=2",
                "--policy.window_min_length=8",
                "--policy.window_max_length=16",
                "--policy.drop_n_last_frames=7",
            ],
            seeds=[0],
        ),
        eval=EvalStageConfig(task=",".join(EVAL_TASKS), n_episodes=1, batch_size=1, episode_length=10),
    )


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    out = tmp_path_factory.mktemp("pipeline") / "results"
    lines: list[str] = []
    runner = run(tiny_config(out), say=lines.append)
    return out, runner, lines


def test_every_stage_ran_and_its_output_exists(finished):
    out, runner, lines = finished
    assert set(runner.decisions.values()) == {Decision.RUN}
    for stage in runner.stages:
        state = read_state(stage.output)
        assert state["complete"] and state["fingerprint"] == stage.fingerprint, stage.name
        assert stage.output.exists(), stage.name
    text = "\n".join(lines)
    assert (
        "lerobot-train --config_path=" in text and "lerobot_play.pipeline.eval_cli" in text
    )  # commands printed
    assert re.search(r"\[\d+/\d+ \| elapsed \d+m\d\ds \| ETA", text)
    assert (out / "commands.sh").read_text().count("lerobot-train") == 3  # Play-BC + 2 LMP


def test_datasets_and_checkpoints_load_with_stock_classes(finished):
    from lerobot.datasets import LeRobotDataset

    from lerobot_play.policies.lmp.modeling_lmp import LMPPolicy
    from lerobot_play.policies.play_bc.modeling_play_bc import PlayBCPolicy

    out, _, _ = finished
    human = LeRobotDataset("local/h", root=out / "data" / "human", video_backend="pyav")
    cloned = LeRobotDataset(
        "local/c", root=out / "data" / "cloned_0.004h_4.8s" / "dataset", video_backend="pyav"
    )
    merged = LeRobotDataset(
        "local/m", root=out / "data" / "merged" / "human_cloned_0.004h_4.8s", video_backend="pyav"
    )
    assert merged.num_episodes == human.num_episodes + cloned.num_episodes
    assert merged.num_frames == human.num_frames + cloned.num_frames
    assert merged[merged.num_frames - 1]["source"] == "cloned"
    pbc = PlayBCPolicy.from_pretrained(
        out / "models" / "play_bc" / "checkpoints" / "last" / "pretrained_model"
    )
    assert pbc.config.decoder_hidden_size == 16
    for cond in ("human", "human_cloned_0.004h_4.8s"):
        lmp = LMPPolicy.from_pretrained(
            out / "models" / "lmp" / cond / "seed0" / "checkpoints" / "last" / "pretrained_model"
        )
        assert lmp.config.latent_dim == 4


def test_commands_sh_merge_line_runs_by_hand(finished, tmp_path):
    """The merge line of commands.sh is a runnable stock command giving the pipeline's merged dataset."""
    import shlex
    import subprocess

    from lerobot.datasets import LeRobotDataset

    out, _, _ = finished
    lines = (out / "commands.sh").read_text().splitlines()
    merge = next(
        line for line in lines if "lerobot-edit-dataset" in line and "--operation.type=merge" in line
    )
    argv = [a for a in shlex.split(merge) if not a.startswith("--new_root=")]
    subprocess.run([*argv, f"--new_root={tmp_path / 'by_hand'}"], check=True, capture_output=True)
    by_hand = LeRobotDataset("local/b", root=tmp_path / "by_hand", video_backend="pyav")
    merged = LeRobotDataset(
        "local/m", root=out / "data" / "merged" / "human_cloned_0.004h_4.8s", video_backend="pyav"
    )
    assert (by_hand.num_episodes, by_hand.num_frames) == (merged.num_episodes, merged.num_frames)
    column = "observation.state"
    assert np.array_equal(
        np.stack(by_hand.hf_dataset.with_format("numpy")[column]),
        np.stack(merged.hf_dataset.with_format("numpy")[column]),
    )


def _mean_from_eval_json(path) -> float:
    info = json.loads(path.read_text())
    rates = [sum(t["metrics"]["successes"]) / len(t["metrics"]["successes"]) for t in info["per_task"]]
    assert len(rates) == len(EVAL_TASKS)
    return 100 * sum(rates) / len(rates)


def test_report_numbers_are_the_eval_json_numbers(finished):
    out, _, _ = finished
    report = (out / "report.md").read_text()
    for cond, label in (("human", "human"), ("human_cloned_0.004h_4.8s", "human+cloned 0.004h")):
        mean = _mean_from_eval_json(out / "eval" / cond / "seed0" / "eval_info.json")
        row = re.search(rf"^\| {re.escape(label)} \|[^\n]*\| ([0-9.]+) \+- ([0-9.]+) \|", report, re.M)
        assert row, f"no row for {label} in report.md"
        assert float(row.group(1)) == pytest.approx(mean, abs=0.05) and float(row.group(2)) == 0.0
        assert (out / "eval" / cond / "seed0" / "eval_report.md").is_file()
    for needle in ("65.6", "74.6", "## Hardware", "torch:", "mujoco:", "lerobot:", "LMP seeds: [0]"):
        assert needle in report
    human_frames = json.loads((out / "data" / "human" / "meta" / "info.json").read_text())["total_frames"]
    assert re.search(rf"^\| record \(`[^`]+`\) \| human \| \d+ \| {human_frames} \|", report, re.M)
    for png in ("success_vs_hours.png", "coverage.png", "coverage_rate.png"):
        assert (out / "analyses" / png).read_bytes()[:4] == b"\x89PNG"


def test_report_follows_an_edited_eval_json(finished):
    """Flip one task's result in an eval JSON, re-run only the analyses: the report shows the new number."""
    out, _, _ = finished
    path = out / "eval" / "human" / "seed0" / "eval_info.json"
    info = json.loads(path.read_text())
    info["per_task"][0]["metrics"]["successes"] = [not info["per_task"][0]["metrics"]["successes"][0]]
    path.write_text(json.dumps(info))
    cfg = tiny_config(out)
    cfg.force = ["analyses"]
    again = run(cfg, say=lambda _line: None)
    assert (
        again.decisions["analyses"] is Decision.RUN
        and again.decisions["eval_human_seed0_neutral"] is Decision.SKIP
    )
    row = re.search(r"^\| human \|[^\n]*\| ([0-9.]+) \+- ", (out / "report.md").read_text(), re.M)
    assert float(row.group(1)) == pytest.approx(_mean_from_eval_json(path), abs=0.05)


def test_second_run_skips_every_stage(finished):
    out, runner, _ = finished
    before = (out / "report.md").read_text()
    t0 = time.monotonic()
    again = run(tiny_config(out), say=lambda _line: None)
    assert set(again.decisions.values()) == {Decision.SKIP}
    assert time.monotonic() - t0 < RESUME_BUDGET_S
    assert (out / "report.md").read_text() == before


def test_only_reports_the_selected_conditions(finished, tmp_path):
    """A copy of the finished run, re-run with --only: the selected stages are reused, human play's LMP is
    not in the analyses, and the report says so."""
    out = tmp_path / "results"
    shutil.copytree(finished[0], out)
    cfg = tiny_config(out)
    cfg.only = ["*cloned*"]
    again = run(cfg, say=lambda _line: None)
    assert "train_lmp_human_seed0" not in again.decisions
    assert again.decisions["train_lmp_human_cloned_0.004h_4.8s_seed0"] is Decision.SKIP
    assert again.decisions["analyses"] is Decision.RUN  # over other evals than the full run's
    success = json.loads((out / "analyses" / "success.json").read_text())
    assert [c["name"] for c in success["conditions"]] == ["human+cloned 0.004h"]
    report = (out / "report.md").read_text()
    assert "| human only | 65.6 +- 1.2 % | not in this run (`--only`) |" in report
    assert "--only=['*cloned*']" in report
    table = report[report.index("## 18-task success") : report.index("## Paper vs this run")]
    assert "| human+cloned 0.004h |" in table and not re.search(r"^\| human \|", table, re.M)
