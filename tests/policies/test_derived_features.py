"""The play policies leave ``observation.block_rotation`` out of their inputs: a dataset written with it and
one written without it (the schema before it existed) train the same policy, loss for loss."""

from __future__ import annotations

import pytest
import torch
from lerobot.datasets import LeRobotDataset
from lerobot.policies.factory import make_policy, make_policy_config, make_pre_post_processors
from play_datasets import write_play_dataset

from lerobot_play.datasets import features as F

TINY = {
    "play_bc": {"rnn_hidden_size": 16, "rnn_num_layers": 1, "num_mixture_components": 2},
    "gcbc": {"decoder_hidden_size": 16, "decoder_num_layers": 1, "num_mixture_components": 2},
    "lmp": {
        "decoder_hidden_size": 16,
        "decoder_num_layers": 1,
        "num_mixture_components": 2,
        "latent_dim": 4,
        "posterior_hidden_size": 8,
        "prior_hidden_size": 8,
        "prior_num_layers": 1,
    },
}
WINDOWS = {"window_min_length": 8, "window_max_length": 8}
"""Windows that fit the shortest test episode but one (the play datasets' episodes are 5-90 frames)."""


@pytest.fixture(scope="module")
def schemas(tmp_path_factory) -> dict[str, LeRobotDataset]:
    """The same frames written without (``old``) and with (``new``) the block rotation."""
    out = {}
    for name, block_rotation in (("old", False), ("new", True)):
        root = tmp_path_factory.mktemp(name) / "ds"
        write_play_dataset(root, features=F.dataset_features(block_rotation=block_rotation))
        out[name] = LeRobotDataset("local/policy_test", root=root)
    return out


def _one_step(policy_type: str, dataset: LeRobotDataset) -> tuple[dict, dict, float]:
    """(input features, preprocessed batch, loss) of one training step as lerobot-train makes it."""
    torch.manual_seed(0)
    cfg = make_policy_config(policy_type, device="cpu", push_to_hub=False, **TINY[policy_type], **WINDOWS)
    policy = make_policy(cfg, ds_meta=dataset.meta)
    pre, _ = make_pre_post_processors(cfg, dataset_stats=dataset.meta.stats)
    frames = [dataset[i] for i in (50, 60, 70, 80)]  # inside the 90-frame episode
    tensors = [key for key, value in frames[0].items() if isinstance(value, torch.Tensor)]
    batch = pre({key: torch.stack([f[key] for f in frames]) for key in tensors})
    torch.manual_seed(1)
    loss, _ = policy.forward(batch)
    loss.backward()
    return dict(policy.config.input_features), batch, loss.item()


@pytest.mark.parametrize("policy_type", sorted(TINY))
def test_a_play_policy_trains_the_same_with_and_without_the_block_rotation(schemas, policy_type):
    assert F.OBS_BLOCK_ROTATION in schemas["new"].meta.features
    assert F.OBS_BLOCK_ROTATION in schemas["new"].meta.stats  # LeRobot computes its stats, unused here
    old_inputs, old_batch, old_loss = _one_step(policy_type, schemas["old"])
    new_inputs, new_batch, new_loss = _one_step(policy_type, schemas["new"])
    assert set(old_inputs) == set(new_inputs) == {F.OBS_STATE, F.OBS_ENV_STATE}
    assert F.OBS_BLOCK_ROTATION in new_batch  # the loader hands it over; the policy never reads it
    for key in (F.OBS_STATE, F.OBS_ENV_STATE, F.ACTION):
        torch.testing.assert_close(new_batch[key], old_batch[key], rtol=0, atol=0)
    assert new_loss == old_loss and torch.isfinite(torch.tensor(new_loss))
