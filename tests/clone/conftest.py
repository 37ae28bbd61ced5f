"""Fixtures of the cloned-play tests: a tiny random-weight Play-BC checkpoint and a tiny human dataset."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import lerobot_play  # noqa: F401  (registers play_bc)
from lerobot_play.datasets import features as F

TINY_HIDDEN = 32
"""Recurrent units of the tiny test policy."""
HUMAN_FRAMES = 150
"""Frames of the tiny human dataset."""
HUMAN_EPISODE_FRAMES = 50


def save_tiny_play_bc(path: Path, action_stats: dict[str, np.ndarray]) -> Path:
    """A random-init Play-BC (1 x 32 LSTM) with its stock processors, saved like lerobot-train does."""
    import torch
    from lerobot.configs.types import FeatureType, PolicyFeature

    from lerobot_play.policies.play_bc.configuration_play_bc import PlayBCConfig
    from lerobot_play.policies.play_bc.modeling_play_bc import PlayBCPolicy
    from lerobot_play.policies.play_bc.processor_play_bc import make_play_bc_pre_post_processors

    torch.manual_seed(0)
    cfg = PlayBCConfig(
        decoder_hidden_size=TINY_HIDDEN,
        decoder_num_layers=1,
        num_mixture_components=2,
        device="cpu",
        push_to_hub=False,
        input_features={
            F.OBS_STATE: PolicyFeature(FeatureType.STATE, (F.STATE_DIM,)),
            F.OBS_ENV_STATE: PolicyFeature(FeatureType.ENV, (F.ENV_DIM,)),
        },
        output_features={F.ACTION: PolicyFeature(FeatureType.ACTION, (F.ACTION_DIM,))},
    )
    stats = {
        key: {k: torch.as_tensor(v, dtype=torch.float32) for k, v in s.items()}
        for key, s in action_stats.items()
    }
    policy = PlayBCPolicy(cfg)
    pre, post = make_play_bc_pre_post_processors(cfg, dataset_stats=stats)
    policy.save_pretrained(path)
    pre.save_pretrained(path)
    post.save_pretrained(path)
    return path


def record_human_play(root: Path, seed: int = 0) -> Path:
    """A small human-play dataset recorded in the real Playroom by the scripted play operator."""
    from lerobot_play.datasets.human_play import record_play
    from lerobot_play.datasets.writer import PlayDatasetWriter

    with PlayDatasetWriter(root, source="human", producer="play_operator/test") as writer:
        record_play(writer, total_frames=HUMAN_FRAMES, episode_frames=HUMAN_EPISODE_FRAMES, seed=seed)
    return root


@pytest.fixture(scope="session")
def human_root(tmp_path_factory) -> Path:
    """A ~150-frame human play dataset of a few episodes (read-only for the tests)."""
    return record_human_play(tmp_path_factory.mktemp("human") / "human")


@pytest.fixture(scope="session")
def tiny_policy(tmp_path_factory, human_root) -> Path:
    """A random-weight tiny Play-BC checkpoint normalized with the human dataset's stats."""
    from lerobot.datasets import LeRobotDatasetMetadata

    stats = LeRobotDatasetMetadata("local/human", root=human_root).stats
    wanted = {key: stats[key] for key in (F.OBS_STATE, F.OBS_ENV_STATE, F.ACTION)}
    return save_tiny_play_bc(tmp_path_factory.mktemp("ckpt") / "pretrained_model", wanted)
