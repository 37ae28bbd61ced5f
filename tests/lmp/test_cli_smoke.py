"""Stock CLIs end to end: lerobot-train a tiny LMP on a source-selected subset, lerobot-eval it on two
Playroom tasks, then ``lerobot-play eval-report`` on the real eval_info.json."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from lerobot_play.datasets.sources import episodes_with_sources

BIN = Path(sys.executable).parent
CLI_TIMEOUT_S = 300
EVAL_TASKS = ("open_drawer", "push_red")


def _run(args: list[str]) -> subprocess.CompletedProcess:
    env = {**os.environ, "OMP_NUM_THREADS": "1"}  # tiny models: one thread is faster on a shared box
    out = subprocess.run(args, capture_output=True, text=True, timeout=CLI_TIMEOUT_S, env=env)
    assert out.returncode == 0, f"{args[0]} failed:\n{out.stdout[-3000:]}\n{out.stderr[-5000:]}"
    return out


@pytest.fixture(scope="module")
def trained_lmp(goal_dataset_root, tmp_path_factory) -> Path:
    out_dir = tmp_path_factory.mktemp("lmp_train") / "out"
    episodes = episodes_with_sources(goal_dataset_root, ["human", "cloned"])
    _run(
        [
            str(BIN / "lerobot-train"),
            "--policy.type=lmp",
            "--dataset.repo_id=local/lmp_test",
            f"--dataset.root={goal_dataset_root}",
            f"--dataset.episodes={json.dumps(episodes)}",
            "--dataset.video_backend=pyav",
            "--policy.device=cpu",
            "--policy.push_to_hub=false",
            "--policy.decoder_hidden_size=16",
            "--policy.decoder_num_layers=1",
            "--policy.num_mixture_components=2",
            "--policy.latent_dim=4",
            "--policy.posterior_hidden_size=8",
            "--policy.prior_hidden_size=8",
            "--policy.prior_num_layers=1",
            "--policy.window_min_length=8",
            "--policy.window_max_length=16",
            "--policy.drop_n_last_frames=7",
            "--policy.kl_warmup_steps=2",
            "--policy.replan_every=4",
            "--steps=3",
            "--batch_size=4",
            "--num_workers=0",
            "--save_freq=3",
            "--log_freq=1",
            "--env_eval_freq=0",
            "--trackio.enable=false",
            f"--output_dir={out_dir}",
        ]
    )
    return out_dir / "checkpoints" / "last" / "pretrained_model"


def test_lerobot_train_lmp_checkpoint(trained_lmp):
    from lerobot_play.policies.lmp.modeling_lmp import LMPPolicy

    config = json.loads((trained_lmp / "config.json").read_text())
    assert config["type"] == "lmp" and config["latent_dim"] == 4
    steps = json.loads((trained_lmp / "policy_preprocessor.json").read_text())["steps"]
    names = [s["registry_name"] for s in steps]
    assert (
        names.index("play_goal_pack") < names.index("normalizer_processor") < names.index("play_goal_unpack")
    )
    policy = LMPPolicy.from_pretrained(trained_lmp)
    assert int(policy.train_steps) == 3  # update() ran after every optimizer step
    assert policy.kl_weight == policy.config.kl_beta


def _eval_report_checks(eval_dir: Path, capsys=None) -> None:
    """``lerobot-play eval-report`` on ``eval_dir/eval_info.json``: as a subprocess, or in-process with capsys."""
    args = [f"--eval_info={eval_dir / 'eval_info.json'}"]
    if capsys is None:
        stdout = _run([str(BIN / "lerobot-play"), "eval-report", *args]).stdout
    else:
        from lerobot_play.cli import main

        main(["eval-report", *args])  # the dispatcher, in-process
        stdout = capsys.readouterr().out
    report = (eval_dir / "eval_report.md").read_text()
    for name in EVAL_TASKS:
        assert f"| {name} |" in report
    assert "2-task average" in report and "eval_report.png" in stdout
    assert (eval_dir / "eval_report.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_lerobot_eval_cli_two_tasks_then_eval_report(trained_lmp, tmp_path, capsys):
    from lerobot_play.envs.playroom.config import PlayroomEnvConfig

    assert PlayroomEnvConfig.suite_available(), "the held-out suite ships with the package"
    eval_dir = tmp_path / "eval"
    _run(
        [
            str(BIN / "lerobot-eval"),
            f"--policy.path={trained_lmp}",
            "--env.type=playroom",
            f"--env.task={','.join(EVAL_TASKS)}",
            "--env.episode_length=6",
            "--eval.n_episodes=1",
            "--eval.batch_size=1",
            "--eval.use_async_envs=false",
            "--policy.device=cpu",
            f"--output_dir={eval_dir}",
        ]
    )
    info = json.loads((eval_dir / "eval_info.json").read_text())
    assert info["overall"]["n_episodes"] == len(EVAL_TASKS)
    _eval_report_checks(eval_dir, capsys)


@pytest.mark.parametrize("name", ["train_lmp_cpu", "train_lmp_paper", "train_gcbc_cpu", "train_gcbc_paper"])
def test_config_files_parse_into_lerobot_train_configs(name):
    """Each configs/ file parses as stock lerobot-train parses --config_path (GCBC's CLI path is LMP's)."""
    import draccus
    from lerobot.configs.train import TrainPipelineConfig

    path = Path(__file__).resolve().parents[2] / "configs" / f"{name}.json"
    cfg = draccus.parse(TrainPipelineConfig, config_path=str(path), args=["--dataset.repo_id=local/x"])
    policy_type = name.split("_")[1]
    cpu = name.endswith("cpu")
    assert cfg.policy.type == policy_type and cfg.batch_size == 64 and cfg.policy.push_to_hub is False
    if cpu:  # the CPU recipe (docs/lmp.md)
        assert (cfg.policy.decoder_type, cfg.policy.action_head) == ("mlp", "gaussian")
        assert (cfg.policy.state_encoding, cfg.policy.goal_relabelling) == ("continuous", "attempts")
        assert cfg.policy.action_selection == "mean"  # the Gaussian's mean, not mean + N(0, action_std)
        if policy_type == "lmp":
            assert cfg.policy.plan_selection == "mean"
    assert cfg.policy.decoder_hidden_size == (256 if name.endswith("cpu") else 2048)
    assert cfg.policy.drop_n_last_frames == cfg.policy.window_min_length - 1
