"""Tiny real LeRobotDatasets for the policy tests, written with the project's feature schema."""

from pathlib import Path

import pytest
from play_datasets import EPISODE_LENGTHS, write_play_dataset  # noqa: E402,F401

import lerobot_play  # noqa: F401  (registers play_bc)


@pytest.fixture(scope="session")
def play_dataset_root(tmp_path_factory) -> Path:
    """Root of a 4-episode (205 frames) play dataset, shared by the policy tests (read-only)."""
    return write_play_dataset(tmp_path_factory.mktemp("play_ds") / "ds")


@pytest.fixture(scope="session")
def play_dataset(play_dataset_root):
    from lerobot.datasets import LeRobotDataset

    return LeRobotDataset("local/policy_test", root=play_dataset_root)


@pytest.fixture(autouse=True)
def _one_torch_thread():
    """The test models are tiny: one intra-op thread is as fast, and far faster on a shared, busy box."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)
