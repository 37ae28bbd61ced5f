"""End to end with the stock CLIs: lerobot-train a tiny Play-BC, then lerobot-eval it in the Playroom."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from lerobot_play.datasets.features import OBS_ENV_STATE, OBS_STATE

BIN = Path(sys.executable).parent
CLI_TIMEOUT_S = 240


def _run(args: list[str]) -> subprocess.CompletedProcess:
    env = {**os.environ, "OMP_NUM_THREADS": "1"}  # tiny model: one thread, robust on a busy machine
    out = subprocess.run(args, capture_output=True, text=True, timeout=CLI_TIMEOUT_S, env=env)
    assert out.returncode == 0, f"{args[0]} failed:\n{out.stdout[-3000:]}\n{out.stderr[-5000:]}"
    return out


@pytest.fixture(scope="module")
def trained(play_dataset_root, tmp_path_factory) -> Path:
    out_dir = tmp_path_factory.mktemp("train") / "out"
    _run(
        [
            str(BIN / "lerobot-train"),
            "--policy.type=play_bc",
            "--dataset.repo_id=local/policy_test",
            f"--dataset.root={play_dataset_root}",
            "--dataset.video_backend=pyav",
            "--policy.device=cpu",
            "--policy.push_to_hub=false",
            "--policy.decoder_hidden_size=32",
            "--policy.decoder_num_layers=1",
            "--policy.num_mixture_components=2",
            "--steps=4",
            "--batch_size=4",
            "--num_workers=0",
            "--save_freq=4",
            "--log_freq=2",
            "--env_eval_freq=0",
            "--trackio.enable=false",
            f"--output_dir={out_dir}",
        ]
    )
    return out_dir / "checkpoints" / "last" / "pretrained_model"


def test_lerobot_train_writes_a_loadable_checkpoint(trained):
    from lerobot_play.policies.play_bc.modeling_play_bc import PlayBCPolicy

    config = json.loads((trained / "config.json").read_text())
    assert config["type"] == "play_bc" and config["decoder_hidden_size"] == 32
    for name in ("model.safetensors", "policy_preprocessor.json", "policy_postprocessor.json"):
        assert (trained / name).is_file()
    policy = PlayBCPolicy.from_pretrained(trained)
    policy.reset()
    action = policy.select_action({OBS_STATE: torch.zeros(2, 8), OBS_ENV_STATE: torch.zeros(2, 11)})
    assert action.shape == (2, 8)


def test_lerobot_eval_rolls_out_in_the_playroom(trained, tmp_path):
    from lerobot.envs.configs import EnvConfig

    import lerobot_play  # noqa: F401

    assert "playroom" in EnvConfig.get_known_choices()

    env_cls = EnvConfig.get_choice_class("playroom")
    task = env_cls().task_names[0]  # one task: n_episodes is per task
    _run(
        [
            str(BIN / "lerobot-eval"),
            f"--policy.path={trained}",
            "--env.type=playroom",
            f"--env.task={task}",
            "--env.episode_length=8",
            "--eval.n_episodes=1",
            "--eval.batch_size=1",
            "--eval.use_async_envs=false",
            "--policy.device=cpu",
            f"--output_dir={tmp_path / 'eval'}",
        ]
    )
    info = json.loads((tmp_path / "eval" / "eval_info.json").read_text())
    assert info["overall"]["n_episodes"] == 1


def test_lerobot_train_resumes_a_checkpoint_saved_with_the_old_field_names(trained, tmp_path):
    """``--config_path=.../train_config.json --resume=true`` on a checkpoint whose config.json and
    train_config.json name the decoder ``rnn_num_layers`` / ``rnn_hidden_size``: it loads as the new names
    (one warning line) and the checkpoints it writes use the new names."""
    from lerobot_play.policies.play_bc.configuration_play_bc import RENAMED_FIELDS

    run = tmp_path / "run"
    shutil.copytree(trained.parents[2], run, symlinks=True)
    checkpoint = run / "checkpoints" / "last" / "pretrained_model"
    old = {new: old for old, new in RENAMED_FIELDS.items()}
    for name in ("config.json", "train_config.json"):
        saved = json.loads((checkpoint / name).read_text())
        policy = saved if name == "config.json" else saved["policy"]
        renamed = {old.get(k, k): v for k, v in policy.items()}
        (checkpoint / name).write_text(
            json.dumps(renamed if name == "config.json" else {**saved, "policy": renamed})
        )
    out = _run(
        [
            str(BIN / "lerobot-train"),
            f"--config_path={checkpoint / 'train_config.json'}",
            "--resume=true",
            "--steps=6",
            "--save_freq=6",
            f"--output_dir={run}",
        ]
    )
    assert (
        "PlayBCConfig: read the old field names rnn_num_layers=1 as decoder_num_layers, rnn_hidden_size=32 as "
        "decoder_hidden_size (saved configs use the new names)"
    ) in out.stdout + out.stderr
    resumed = run / "checkpoints" / "000006" / "pretrained_model"
    for name in ("config.json", "train_config.json"):
        saved = json.loads((resumed / name).read_text())
        policy = saved if name == "config.json" else saved["policy"]
        assert (policy["decoder_num_layers"], policy["decoder_hidden_size"]) == (1, 32)
        assert not set(RENAMED_FIELDS) & set(policy)
