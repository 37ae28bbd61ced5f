"""Tiny real LeRobotDatasets and tiny LMP/GCBC policies for the goal-conditioned policy tests."""

from pathlib import Path

import pytest
from play_datasets import write_play_dataset

import lerobot_play  # noqa: F401  (registers lmp, gcbc and the goal processor steps)

EPISODES = ((30, "human"), (50, "cloned"), (20, "random"), (60, "human"))
"""(length, source) of each episode of the shared test dataset: 160 frames."""

TINY = {
    "decoder_hidden_size": 32,
    "decoder_num_layers": 1,
    "num_mixture_components": 3,
    "window_min_length": 8,
    "window_max_length": 16,
    "drop_n_last_frames": 0,
    "device": "cpu",
    "push_to_hub": False,
}
"""Overrides that make a goal-conditioned config tiny (shared by LMP and GCBC)."""

TINY_LMP = {
    **TINY,
    "latent_dim": 4,
    "posterior_hidden_size": 16,
    "prior_hidden_size": 16,
    "prior_num_layers": 1,
}


def write_goal_dataset(root: Path, episodes=EPISODES, seed: int = 0) -> Path:
    """The shared play dataset of ``play_datasets`` with the episodes' lengths and sources of ``episodes``."""
    lengths, sources = zip(*episodes, strict=True)
    return write_play_dataset(root, lengths, seed, sources=list(sources), repo_id="local/lmp_test")


@pytest.fixture(scope="session")
def goal_dataset_root(tmp_path_factory) -> Path:
    """Root of the shared 4-episode test dataset (read-only)."""
    return write_goal_dataset(tmp_path_factory.mktemp("lmp_ds") / "ds")


@pytest.fixture(scope="session")
def goal_dataset_meta(goal_dataset_root):
    from lerobot.datasets import LeRobotDatasetMetadata

    return LeRobotDatasetMetadata("local/lmp_test", root=goal_dataset_root)


def make_tiny_policy(policy_type: str, meta=None, **overrides):
    """A tiny ``lmp`` or ``gcbc`` policy built by LeRobot's own factory from the dataset metadata."""
    from lerobot.policies.factory import make_policy, make_policy_config

    fields = {**(TINY_LMP if policy_type == "lmp" else TINY), **overrides}
    cfg = make_policy_config(policy_type, **fields)
    return make_policy(cfg, ds_meta=meta)


@pytest.fixture
def tiny_policy(goal_dataset_meta):
    """Factory: ``tiny_policy("lmp", **overrides)`` builds a tiny policy on the shared test dataset."""

    def build(policy_type: str, **overrides):
        return make_tiny_policy(policy_type, goal_dataset_meta, **overrides)

    return build


@pytest.fixture(autouse=True)
def _one_torch_thread():
    """Tiny models run fastest on one thread; on a shared 2-core box two spinning threads can be ~10x slower."""
    import torch

    previous = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(previous)
