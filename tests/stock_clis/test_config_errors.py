"""A failed plugin config check reaches lerobot-train/-eval/-record users as one line, before anything is written.

Parsed in-process the way the stock CLIs parse (draccus over their pipeline configs, with the exit mode the
discovery shim turns on), plus one real ``lerobot-train`` and ``lerobot-eval`` run each.
"""

from __future__ import annotations

import os
import subprocess

import draccus
import pytest
from lerobot.configs.eval import EvalPipelineConfig
from lerobot.configs.train import TrainPipelineConfig
from stock_cli import BIN

from lerobot_play import config_checks
from lerobot_play.envs.playroom.config import ALL_TASK_NAMES

TRAIN = ["--dataset.repo_id=local/none"]
RECORD = ["--dataset.repo_id=local/none", "--dataset.single_task=play"]
UNKNOWN_TASK = (
    f"error: env.task: unknown task(s) ['fly']; expected 'all', 'chains' or names from {list(ALL_TASK_NAMES)}"
)

CASES = [
    (
        "train",
        ["--policy.type=play_bc", "--policy.window_min_length=0"],
        "error: PlayBCConfig.window_min_length must be >= 1, got 0",
    ),
    (
        "train",
        ["--policy.type=play_bc", "--policy.rnn_type=foo"],
        "error: PlayBCConfig.rnn_type must be one of ('lstm', 'gru'), got 'foo'",
    ),
    (
        "train",
        ["--policy.type=play_bc", "--policy.temperature=0"],
        "error: PlayBCConfig.temperature must be > 0, got 0.0",
    ),
    (
        "train",
        ["--policy.type=play_bc", "--policy.rnn_hidden_size=64", "--policy.decoder_hidden_size=128"],
        "error: PlayBCConfig.rnn_hidden_size=64 and decoder_hidden_size=128: rnn_hidden_size is the old name "
        "of decoder_hidden_size; give decoder_hidden_size only",
    ),
    (
        "train",
        ["--policy.type=lmp", "--policy.kl_beta=-1"],
        "error: LMPConfig.kl_beta must be >= 0, got -1.0",
    ),
    (
        "train",
        ["--policy.type=lmp", "--policy.goal_space=pixels"],
        "error: LMPConfig.goal_space must be one of ('full', 'env'), got 'pixels'",
    ),
    (
        "train",
        ["--policy.type=gcbc", "--policy.window_min_length=10", "--policy.window_max_length=5"],
        "error: GCBCConfig.window_max_length must be >= window_min_length (10), got 5",
    ),
    (
        "train",
        ["--policy.type=gcbc", "--policy.rnn_type=foo"],
        "error: GCBCConfig.rnn_type must be one of ('lstm', 'gru'), got 'foo'",
    ),
    ("eval", ["--env.type=playroom", "--env.task=fly"], UNKNOWN_TASK),
    (
        "eval",
        ["--env.type=playroom", "--env.episode_length=0"],
        "error: env.episode_length: expected a positive int, got 0",
    ),
    (
        "eval",
        ["--env.type=playroom", "--env.obs_type=rgb"],
        "error: env.obs_type: expected one of ['state', 'pixels_agent_pos', 'pixels_state'], got 'rgb'",
    ),
    (
        "record",
        ["--robot.type=playroom_sim", "--robot.image_size=4"],
        "error: robot.image_size: expected 16..480 (pixels), got 4",
    ),
    (
        "record",
        ["--robot.type=playroom_sim", "--robot.auto_reset_steps=-1"],
        "error: robot.auto_reset_steps: expected >= 0 (0 = never), got -1",
    ),
    (
        "record",
        ["--robot.type=playroom_sim", "--robot.render_cameras=[front]"],
        "error: robot.render_cameras: expected some of ['side', 'opposite', 'top'], got ['front']",
    ),
    (
        "record",
        ["--robot.type=playroom_sim", "--teleop.type=play_operator", "--teleop.seed=-3"],
        "error: teleop.seed: expected an integer >= 0, got -3",
    ),
]


def _pipeline(cli: str) -> tuple[type, list[str]]:
    if cli == "train":
        return TrainPipelineConfig, TRAIN
    if cli == "eval":
        return EvalPipelineConfig, []
    from lerobot.scripts.lerobot_record import RecordConfig

    return RecordConfig, RECORD


@pytest.mark.parametrize(("cli", "args", "line"), CASES, ids=[" ".join(c[1][1:]) for c in CASES])
def test_check_ends_the_stock_parse_with_its_line(monkeypatch, cli, args, line):
    monkeypatch.setattr(config_checks, "_exit_on_failure", True)
    config_class, required = _pipeline(cli)
    with pytest.raises(SystemExit) as stop:
        draccus.parse(config_class=config_class, args=[*args, *required])
    assert stop.value.code == line


def _stock(tmp_path, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    return subprocess.run([*args], capture_output=True, text=True, timeout=120, env=env, cwd=tmp_path)


def test_lerobot_train_reports_the_check_in_one_line(tmp_path):
    out = tmp_path / "out"
    args = ["--policy.type=play_bc", "--policy.window_min_length=0", *TRAIN, f"--output_dir={out}"]
    run = _stock(tmp_path, str(BIN / "lerobot-train"), *args)
    assert run.returncode == 1
    assert run.stderr.strip().splitlines()[-1] == "error: PlayBCConfig.window_min_length must be >= 1, got 0"
    assert "Traceback" not in run.stderr and not out.exists()


def test_lerobot_eval_reports_the_check_in_one_line(tmp_path):
    out = tmp_path / "out"
    args = ["--env.type=playroom", "--env.task=fly", "--policy.type=play_bc", f"--output_dir={out}"]
    run = _stock(tmp_path, str(BIN / "lerobot-eval"), *args)
    assert run.returncode == 1
    assert run.stderr.strip().splitlines()[-1] == UNKNOWN_TASK
    assert "Traceback" not in run.stderr and not out.exists()
