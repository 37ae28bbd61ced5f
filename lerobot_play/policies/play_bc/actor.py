"""Unroll a trained Play-BC in N envs at once, from Python (e.g. to generate cloned play).

    actor = PlayBCActor.from_pretrained("outputs/train/.../checkpoints/last/pretrained_model")
    actor.reset()                                         # new episodes in every env
    actions = actor.act(agent_pos, environment_state)     # (N, 8), (N, 11) -> (N, 8) float32, real units
    actor.reset(done)                                     # restart only the envs where done (N,) is True

The actor wraps the checkpoint's stock pre/post-processors (normalize, unnormalize) and the policy's
single-step recurrent path; its recurrent state lives in the policy between calls.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from lerobot_play.datasets.features import OBS_ENV_STATE, OBS_STATE


class PlayBCActor:
    """Batched acting with a Play-BC checkpoint on numpy observations.

    Args:
        policy: a ``PlayBCPolicy`` (in eval mode).
        preprocessor: its preprocessor pipeline (normalizes observations).
        postprocessor: its postprocessor pipeline (unnormalizes actions).
    """

    def __init__(self, policy, preprocessor, postprocessor) -> None:
        self.policy = policy.eval()
        self.preprocessor = preprocessor
        self.postprocessor = postprocessor
        self.policy.reset()

    @classmethod
    def from_pretrained(
        cls,
        path: str | Path,
        device: str = "cpu",
        action_selection: str | None = None,
        temperature: float | None = None,
    ) -> PlayBCActor:
        """Load a checkpoint directory (or Hub repo id) written by ``lerobot-train`` or ``save_pretrained``.

        Args:
            path: the ``pretrained_model`` directory or a Hub repo id.
            device: torch device to act on.
            action_selection: override the checkpoint's ``"sample"`` / ``"mode"`` / ``"mean"``.
            temperature: override the checkpoint's sampling temperature.
        """
        from lerobot.configs import PreTrainedConfig
        from lerobot.policies.factory import make_pre_post_processors

        from lerobot_play.policies.play_bc.modeling_play_bc import PlayBCPolicy

        config = PreTrainedConfig.from_pretrained(path)
        if config.type != PlayBCPolicy.name:
            raise ValueError(f"{path} holds a {config.type!r} policy; expected 'play_bc'")
        config.device = device
        if action_selection is not None:
            config.action_selection = action_selection
        if temperature is not None:
            config.temperature = temperature
        config.__post_init__()  # re-validate the overrides
        policy = PlayBCPolicy.from_pretrained(path, config=config)
        pre, post = make_pre_post_processors(
            config,
            pretrained_path=str(path),
            preprocessor_overrides={"device_processor": {"device": device}},
        )
        return cls(policy, pre, post)

    def reset(self, done: np.ndarray | None = None) -> None:
        """Clear the recurrent state of every env (``done`` None) or of the envs where ``done`` is True."""
        if done is None:
            self.policy.reset()
        else:
            self.policy.reset_envs(torch.as_tensor(np.asarray(done, dtype=bool)))

    @torch.no_grad()
    def act(self, agent_pos: np.ndarray, environment_state: np.ndarray) -> np.ndarray:
        """Next actions for N envs.

        Args:
            agent_pos: (N, 8) robot states (the env's ``agent_pos``).
            environment_state: (N, 11) scene states (the env's ``environment_state``).

        Returns:
            (N, 8) float32 actions in the env's units.
        """
        batch = {
            OBS_STATE: torch.as_tensor(np.asarray(agent_pos, dtype=np.float32)),
            OBS_ENV_STATE: torch.as_tensor(np.asarray(environment_state, dtype=np.float32)),
        }
        for key, value in batch.items():
            if value.dim() != 2:
                raise ValueError(f"{key!r} must be a (N, D) batch, got shape {tuple(value.shape)}")
        action = self.postprocessor(self.policy.select_action(self.preprocessor(batch)))
        return action.numpy().astype(np.float32, copy=False)
