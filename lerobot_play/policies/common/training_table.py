"""The training set in RAM for every play policy (Play-BC, LMP, GCBC): checked, loaded, normalized, verified.

``lerobot-train`` hands the policy ``dataset_meta`` and feeds single frames; the policy cuts its windows
from a :class:`~lerobot_play.policies.common.windows.FrameTable` built here. The table is normalized once
with the stock ``NormalizerProcessorStep`` and the same dataset stats the preprocessor uses, and each
training batch is checked against it so a table read from other data or stats cannot train silently.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

import torch
from lerobot.processor import NormalizerProcessorStep
from lerobot.processor.converters import batch_to_transition, transition_to_batch
from torch import Tensor

from lerobot_play.config_checks import config_check
from lerobot_play.datasets.features import ACTION
from lerobot_play.datasets.provenance import check_dataset_stamp
from lerobot_play.policies.common.play_config import PlayPolicyConfig
from lerobot_play.policies.common.windows import FrameTable

logger = logging.getLogger(__name__)

TABLE_CHECK_ATOL = 1e-4
"""Largest allowed gap (normalized units) between the RAM table and the trainer's batch for one frame."""


def check_dataset_features(config: PlayPolicyConfig, features: dict[str, dict]) -> None:
    """Fail fast when a dataset lacks a needed feature or its widths differ from the policy's.

    Raises:
        ValueError: naming the feature, the dataset's shape and the expected one.
    """
    expected = {**config.state_dims, ACTION: config.action_dim}
    for key, width in expected.items():
        if key not in features:
            raise ValueError(f"dataset has no feature {key!r}; {config.type} expects one of shape ({width},)")
        shape = tuple(features[key]["shape"])
        if shape != (width,):
            raise ValueError(
                f"dataset feature {key!r} has shape {shape}; this {config.type} (config or checkpoint) "
                f"expects ({width},)"
            )


def load_frame_table(
    config: PlayPolicyConfig,
    dataset_meta: Any,
    dataset_stats: dict | None,
    on_raw: Callable[[FrameTable], None] | None = None,
) -> FrameTable:
    """Check the features, read the state and action columns into RAM and normalize them once;
    ``on_raw(table)`` is called before normalizing (e.g. to segment the raw states). A dataset stamped with
    other predicate or observation-convention versions is refused (one line under ``lerobot-train``)."""
    root = getattr(dataset_meta, "root", "the dataset")
    config_check(check_dataset_stamp)(dataset_meta.features, root, f"training {config.type}")
    check_dataset_features(config, dataset_meta.features)
    widths = {**config.state_dims, ACTION: config.action_dim}
    table = FrameTable.from_dataset_meta(dataset_meta, widths)
    if on_raw is not None:
        on_raw(table)
    normalizer = NormalizerProcessorStep(
        features={**config.input_features, **config.output_features},
        norm_map=config.normalization_mapping,
        stats=dataset_stats,
    )
    normalized = transition_to_batch(normalizer(batch_to_transition(dict(table.columns))))
    device = torch.device(config.device or "cpu")
    table.map_columns(lambda key, col: normalized[key].to(device=device, dtype=torch.float32).contiguous())
    logger.info("%s window table: %d frames from %s", config.type, table.num_frames, dataset_meta.root)
    return table


def check_table_matches(policy_type: str, batch: dict[str, Tensor], first: dict[str, Tensor]) -> None:
    """The table's first window frame must equal the (normalized) frame the trainer loaded.

    Raises:
        RuntimeError: naming the key and the gap, when they differ by more than ``TABLE_CHECK_ATOL``.
    """
    for key, value in first.items():
        if key not in batch:
            continue
        if value.numel() == 0:  # no frame of the batch to compare (every start was redrawn)
            continue
        gap = (batch[key].to(value.device, value.dtype) - value).abs().max().item()
        if gap > TABLE_CHECK_ATOL:
            raise RuntimeError(
                f"{policy_type} window table disagrees with the trainer's batch for {key!r} (max gap "
                f"{gap:.3g}): the table was read from another dataset, or with other normalization stats"
            )
