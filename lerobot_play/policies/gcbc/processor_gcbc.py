"""Pre/post-processing pipelines of GCBC: LeRobot's default steps plus the goal normalization pair.

See :mod:`lerobot_play.policies.common.goal_processor`: the env's ``observation.goal`` is normalized by
the stock ``normalizer_processor`` with the stats of the state it mirrors. Training windows and their
hindsight goals are built in the policy (``modeling_gcbc``), not here.
"""

from __future__ import annotations

from typing import Any

import torch
from lerobot.processor import PolicyAction, PolicyProcessorPipeline

from lerobot_play.policies.common.goal_processor import make_goal_conditioned_pre_post_processors
from lerobot_play.policies.gcbc.configuration_gcbc import GCBCConfig


def make_gcbc_pre_post_processors(
    config: GCBCConfig,
    dataset_stats: dict[str, dict[str, torch.Tensor]] | None = None,
) -> tuple[
    PolicyProcessorPipeline[dict[str, Any], dict[str, Any]],
    PolicyProcessorPipeline[PolicyAction, PolicyAction],
]:
    """Build GCBC's preprocessor and postprocessor from the config's features and the dataset stats."""
    return make_goal_conditioned_pre_post_processors(config, dataset_stats)
