"""Fixtures for the stock LeRobot CLIs run on the plugin's types: a real recorded play dataset and a tiny
trained Play-BC checkpoint, each made once per session through the real commands."""

from __future__ import annotations

from pathlib import Path

import pytest
from stock_cli import BIN, run_cli


@pytest.fixture(scope="session")
def recorded_play(tmp_path_factory) -> Path:
    """Scripted play recorded by ``lerobot-play record``: 24 s of play in 8-s episodes (3+ episodes)."""
    root = tmp_path_factory.mktemp("recorded") / "play"
    run_cli(
        [
            str(BIN / "lerobot-play"),
            "record",
            f"--output_dir={root}",
            "--minutes=0.4",
            "--episode_seconds=8",
            "--seed=0",
        ]
    )
    return root


@pytest.fixture(scope="session")
def play_bc_checkpoint(recorded_play, tmp_path_factory) -> Path:
    """A tiny Play-BC trained by stock ``lerobot-train`` on the recorded play."""
    out = tmp_path_factory.mktemp("train_play_bc") / "out"
    run_cli(
        [
            str(BIN / "lerobot-train"),
            "--policy.type=play_bc",
            "--dataset.repo_id=local/recorded_play",
            f"--dataset.root={recorded_play}",
            "--policy.device=cpu",
            "--policy.push_to_hub=false",
            "--policy.decoder_hidden_size=16",
            "--policy.decoder_num_layers=1",
            "--policy.num_mixture_components=2",
            "--steps=2",
            "--batch_size=4",
            "--save_freq=2",
            "--log_freq=1",
            "--trackio.enable=false",
            f"--output_dir={out}",
        ]
    )
    return out / "checkpoints" / "last" / "pretrained_model"
