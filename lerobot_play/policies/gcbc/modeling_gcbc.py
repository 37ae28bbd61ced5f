"""GCBC: goal-conditioned behaviour cloning from play, pi(a_t | s_t, s_g) (LfP's baseline).

It is LMP without the latent plan: the same hindsight-relabelled windows, the same
:class:`~lerobot_play.policies.common.goal_policy.GoalConditionedDecoder` (built with ``latent_dim=0``)
and the same action head; the loss is the action NLL alone.
"""

from __future__ import annotations

from typing import Any

import torch
from lerobot.policies.pretrained import PreTrainedPolicy
from torch import Tensor

from lerobot_play.datasets.features import ACTION
from lerobot_play.policies.common.config_type import check_config_type
from lerobot_play.policies.common.goal_policy import (
    GoalConditionedDecoder,
    GoalInputCache,
    GoalWindowSource,
    TrainingWindows,
    masked_action_nll,
    state_input,
    windows_from_batch,
)
from lerobot_play.policies.common.precision import recurrent_autocast
from lerobot_play.policies.common.recurrent import RecurrentState
from lerobot_play.policies.common.state_delta import PreviousState, fit_state_delta
from lerobot_play.policies.gcbc.configuration_gcbc import GCBCConfig


class GCBCPolicy(PreTrainedPolicy):
    """GCBC as a LeRobot policy (type ``gcbc``).

    Args:
        config: the policy configuration (features filled in by ``make_policy``).
        dataset_stats: dataset statistics; used to normalize the RAM window table.
        dataset_meta: ``LeRobotDatasetMetadata`` of the training set (``lerobot-train``); absent at eval.
    """

    config_class = GCBCConfig
    name = "gcbc"

    def __init__(
        self,
        config: GCBCConfig,
        dataset_stats: dict[str, dict[str, Tensor]] | None = None,
        dataset_meta: Any | None = None,
        **kwargs: Any,
    ) -> None:
        check_config_type(GCBCPolicy, config)
        super().__init__(config)
        config.validate_features()
        self.config = config
        self.decoder = GoalConditionedDecoder(config, latent_dim=0)
        self._source = (
            GoalWindowSource(config, dataset_meta, dataset_stats) if dataset_meta is not None else None
        )
        if self._source is not None:
            fit_state_delta(self.decoder.delta, self._source.table, config.state_keys, config.encode_states)
        self._previous = PreviousState()
        self._goal_input = GoalInputCache()
        self.reset()

    @property
    def window_source(self) -> GoalWindowSource | None:
        """The training set in RAM from which ``forward`` cuts its relabelled windows
        (:class:`~lerobot_play.policies.common.goal_policy.GoalWindowSource`); None when built without
        ``dataset_meta`` (a checkpoint loaded for acting)."""
        return self._source

    @property
    def device(self) -> torch.device:
        return self.decoder.head.proj.weight.device

    # ----------------------------------------------------------------------------------------- acting
    def reset(self) -> None:
        """Forget the decoder state and the restart clock (lerobot-eval: at each rollout start)."""
        self._rnn_state: RecurrentState | None = None
        self._steps_since_restart = 0
        self._previous.reset()
        self._goal_input.clear()

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        """Next action (B, A), normalized units; the decoder state restarts every ``replan_every`` calls.

        Args:
            batch: ``observation.state`` (B, 8), ``observation.environment_state`` (B, 11) and
                ``observation.goal`` (B, 19), normalized by the preprocessor; other keys are ignored.
        """
        state = state_input(self.config, batch, window=False).to(self.device)  # (B, 19)
        goal = self._goal_input(self.config, batch).to(self.device)  # (B, G)
        if self._rnn_state is not None and self._rnn_state[0].shape[1] != state.shape[0]:
            raise ValueError(
                f"batch size changed from {self._rnn_state[0].shape[1]} to {state.shape[0]} envs without a "
                "reset(); call policy.reset() before acting on a new set of envs"
            )
        if self._rnn_state is None or self._steps_since_restart >= self.config.replan_every:
            self._rnn_state = self.decoder.core.initial_state(state.shape[0], self.device, state.dtype)
            self._steps_since_restart = 0
        delta = self._previous.delta(self.decoder.delta, state)  # (B, 19) or None
        dist, self._rnn_state = self.decoder.step(state, goal, None, self._rnn_state, delta)
        self._steps_since_restart += 1
        return dist.select(self.config.action_selection, self.config.temperature)  # (B, A)

    @torch.no_grad()
    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        """One action per env as a chunk of length 1: (B, 1, A). Advances the state like select_action."""
        return self.select_action(batch).unsqueeze(1)

    # --------------------------------------------------------------------------------------- training
    def get_optim_params(self) -> Any:
        return self.parameters()

    @recurrent_autocast
    def forward(self, batch: dict[str, Tensor], reduction: str = "mean") -> tuple[Tensor, dict]:
        """Action NLL over hindsight-relabelled windows (same batch forms as ``LMPPolicy.forward``).

        Returns:
            The loss (nats per real step, summed over action dims; (B,) with ``reduction="none"``) and
            logged scalars.
        """
        if reduction not in ("mean", "none"):
            raise ValueError(f"reduction must be 'mean' or 'none', got {reduction!r}")
        windows = self._training_windows(batch)
        dist = self.decoder(windows.states, windows.goal, previous=windows.previous)  # over (B, T, A)
        nll, nll_per_window = masked_action_nll(dist, windows.actions, windows.is_pad)  # (), (B,)
        info = {"nll": nll.item(), "window_len": windows.lengths.float().mean().item()}
        return (nll_per_window if reduction == "none" else nll), info

    def _training_windows(self, batch: dict[str, Tensor]) -> TrainingWindows:
        if batch[ACTION].dim() == 3:  # already windowed
            windows = windows_from_batch(self.config, batch)
        elif self._source is None:
            raise RuntimeError(
                "GCBC got a batch of single frames but holds no window table: build it with dataset_meta "
                "(lerobot-train does) or pass (B, T, D) windows"
            )
        else:
            windows = self._source.windows(batch)
        return windows.to(self.device)
