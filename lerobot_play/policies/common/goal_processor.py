"""Pre/post-processing of the goal-conditioned policies: LeRobot's default steps plus goal normalization.

At evaluation the env's goal arrives as ``observation.goal`` (B, 19): a state, in the order robot 8 +
environment 11. It must be normalized with the *same* stats as the state it mirrors. The stock
``NormalizerProcessorStep`` only knows stats per key, so two small registered steps route the goal
through it:

1. ``play_goal_pack`` (before ``normalizer_processor``) stacks the goal's robot part under
   ``observation.state`` and its environment part under ``observation.environment_state``, as a new
   leading axis of size 2: (2, B, 8) and (2, B, 11). The normalizer broadcasts its (D,) stats over it.
2. ``play_goal_unpack`` (after it) splits the stacks back into the current state and a normalized
   ``observation.goal`` (B, 19).

Both steps are stateless, so the goal always uses whatever stats the normalizer holds, including the
new dataset's stats that ``lerobot-train --policy.path=...`` (fine-tuning) overrides it with. Batches
without ``observation.goal`` (training batches: the goal is relabelled from the RAM window table) pass
through untouched. The default step names (``device_processor``, ``normalizer_processor``, ...) are
kept, so ``lerobot-eval``'s overrides apply as for built-in policies.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch
from lerobot.configs import PipelineFeatureType, PolicyFeature
from lerobot.processor import (
    ObservationProcessorStep,
    PolicyAction,
    PolicyProcessorPipeline,
    ProcessorStepRegistry,
    make_default_policy_processor_steps,
    make_policy_processor_pipelines,
)
from torch import Tensor

from lerobot_play.datasets.features import (
    ENV_DIM,
    FULL_STATE_DIM,
    OBS_ENV_STATE,
    OBS_GOAL,
    OBS_STATE,
    STATE_DIM,
)

GOAL_PACKED_KEY = "observation.goal_packed"
"""Transient marker set by ``play_goal_pack`` and removed by ``play_goal_unpack``."""

_GOAL_PARTS = ((OBS_STATE, 0, STATE_DIM), (OBS_ENV_STATE, STATE_DIM, STATE_DIM + ENV_DIM))
"""(state key, start, end) of each part of the 19-D goal."""


@dataclass
@ProcessorStepRegistry.register(name="play_goal_pack")
class GoalPackStep(ObservationProcessorStep):
    """Stack the goal's parts under the state keys they mirror so the normalizer uses their stats."""

    def observation(self, observation: dict[str, Any]) -> dict[str, Any]:
        if OBS_GOAL not in observation:
            return observation
        goal = torch.as_tensor(observation.pop(OBS_GOAL))
        if goal.shape[-1] != FULL_STATE_DIM:
            raise ValueError(
                f"{OBS_GOAL!r} must be a {FULL_STATE_DIM}-D state (robot {STATE_DIM} + environment {ENV_DIM}), "
                f"got shape {tuple(goal.shape)}"
            )
        for key, start, end in _GOAL_PARTS:
            if key not in observation:
                raise KeyError(
                    f"goal normalization needs {key!r} next to {OBS_GOAL!r}; got {sorted(observation)}"
                )
            current = torch.as_tensor(observation[key])  # (B, D)
            part = goal[..., start:end].to(current.device, current.dtype)  # (B, D)
            if part.shape != current.shape:
                raise ValueError(
                    f"{OBS_GOAL!r} has shape {tuple(goal.shape)} but {key!r} has {tuple(current.shape)}: "
                    "the goal needs the same batch shape as the state"
                )
            observation[key] = torch.stack([current, part], dim=0)  # (2, B, D)
        observation[GOAL_PACKED_KEY] = torch.ones((), dtype=torch.bool)
        return observation

    def transform_features(
        self, features: dict[PipelineFeatureType, dict[str, PolicyFeature]]
    ) -> dict[PipelineFeatureType, dict[str, PolicyFeature]]:
        return features


@dataclass
@ProcessorStepRegistry.register(name="play_goal_unpack")
class GoalUnpackStep(ObservationProcessorStep):
    """Split the stacks of ``play_goal_pack`` into the current state and ``observation.goal`` (B, 19)."""

    def observation(self, observation: dict[str, Any]) -> dict[str, Any]:
        if observation.pop(GOAL_PACKED_KEY, None) is None:
            return observation
        goal_parts: list[Tensor] = []
        for key, _, _ in _GOAL_PARTS:
            current, part = observation[key].unbind(dim=0)  # (B, D) each
            observation[key] = current
            goal_parts.append(part)
        observation[OBS_GOAL] = torch.cat(goal_parts, dim=-1)  # (B, 19)
        return observation

    def transform_features(
        self, features: dict[PipelineFeatureType, dict[str, PolicyFeature]]
    ) -> dict[PipelineFeatureType, dict[str, PolicyFeature]]:
        return features


def make_goal_conditioned_pre_post_processors(
    config: Any,
    dataset_stats: dict[str, dict[str, Tensor]] | None = None,
) -> tuple[
    PolicyProcessorPipeline[dict[str, Any], dict[str, Any]],
    PolicyProcessorPipeline[PolicyAction, PolicyAction],
]:
    """Default LeRobot steps with the goal routed through the stock normalizer.

    Preprocessor: rename -> add batch dim -> device -> ``play_goal_pack`` -> normalize ->
    ``play_goal_unpack``. Postprocessor: unnormalize -> cpu.

    Args:
        config: an LMP or GCBC config (``input_features``, ``output_features``, ``normalization_mapping``).
        dataset_stats: per-feature statistics of the training set.
    """
    steps = make_default_policy_processor_steps(config, dataset_stats)
    return make_policy_processor_pipelines(
        input_steps=[
            steps.rename_observations,
            steps.add_batch_dim,
            steps.to_device,
            GoalPackStep(),
            steps.normalize,
            GoalUnpackStep(),
        ],
        output_steps=[steps.unnormalize, steps.to_cpu],
    )
