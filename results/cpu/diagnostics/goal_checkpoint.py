"""Shared by the closed-loop diagnostics: load a goal-conditioned checkpoint and act on env observations.

``load_goal_policy`` reads the type (``lmp`` or ``gcbc``) from the checkpoint's ``config.json``;
``act`` runs what ``lerobot-eval`` runs for one step: env observation -> preprocessor ->
``select_action`` -> postprocessor.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from lerobot.policies.factory import make_pre_post_processors

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.policies.gcbc.modeling_gcbc import GCBCPolicy
from lerobot_play.policies.lmp.modeling_lmp import LMPPolicy


def load_goal_policy(checkpoint: Path):
    """(policy in eval mode, preprocessor, postprocessor) of an ``lmp`` or ``gcbc`` checkpoint directory."""
    kind = (Path(checkpoint) / "config.json").read_text()
    cls = LMPPolicy if '"type": "lmp"' in kind else GCBCPolicy
    policy = cls.from_pretrained(checkpoint).eval()
    pre, post = make_pre_post_processors(policy.config, pretrained_path=str(checkpoint))
    return policy, pre, post


def act(policy, pre, post, obs: dict, goal: np.ndarray | None = None) -> np.ndarray:
    """One action (8,) for a single env observation; ``goal`` replaces the observation's goal if given."""
    batch = {
        F.OBS_STATE: torch.as_tensor(obs[F.ENV_KEY_STATE]).unsqueeze(0),
        F.OBS_ENV_STATE: torch.as_tensor(obs[F.ENV_KEY_ENV_STATE]).unsqueeze(0),
        F.OBS_GOAL: torch.as_tensor(obs[F.ENV_KEY_GOAL] if goal is None else goal).unsqueeze(0),
    }
    with torch.no_grad():
        return post(policy.select_action(pre(batch)))[0].numpy()
