"""LMP (Latent Motor Plans): a goal-conditioned play policy with a latent plan z (Lynch et al. 2019).

``LMPPolicy`` is the LeRobot adapter (RAM window data path with hindsight goals, the loss, the plan
and decoder state across ``select_action`` calls, KL warm-up in ``update()``); ``LMPNetwork`` holds the
three pure modules:

- :class:`PlanRecognition`, the posterior q(z | tau): a bidirectional RNN over the window's states and
  actions -> diagonal Gaussian. Training only.
- :class:`PlanProposal`, the prior p(z | s_0, s_g): an MLP on the window's first state and its goal ->
  diagonal Gaussian. At test time it is fed the *current* state and the goal.
- :class:`~lerobot_play.policies.common.goal_policy.GoalConditionedDecoder`, pi(a_t | s_t, s_g, z):
  recurrent, teacher forced, z drawn once per window from the posterior; the mixture-of-discretized-
  logistics head shared with Play-BC.

Loss = action NLL (summed over action dims, averaged over the real steps of the batch)
+ beta * KL(q || p) (averaged over windows), beta = 0.01 (optionally warmed up from 0).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch
from lerobot.policies.pretrained import PreTrainedPolicy
from torch import Tensor, nn
from torch.nn.utils.rnn import pack_padded_sequence

from lerobot_play.datasets.features import ACTION
from lerobot_play.policies.common.discretized_logistic import DiscretizedLogisticMixture
from lerobot_play.policies.common.goal_policy import (
    GoalConditionedDecoder,
    GoalWindowSource,
    TrainingWindows,
    goal_input,
    masked_action_nll,
    state_input,
    windows_from_batch,
)
from lerobot_play.policies.common.recurrent import RecurrentState
from lerobot_play.policies.lmp.configuration_lmp import LMPConfig
from lerobot_play.policies.lmp.gaussian import DiagonalGaussian, GaussianHead


@dataclass
class LMPOutputs:
    """What one teacher-forced pass over a batch of windows produces."""

    posterior: DiagonalGaussian  # over (B, Z)
    prior: DiagonalGaussian  # over (B, Z)
    z: Tensor  # (B, Z), drawn from the posterior
    actions: DiscretizedLogisticMixture  # over (B, T, A)


class LMPPolicy(PreTrainedPolicy):
    """LMP as a LeRobot policy (type ``lmp``).

    Args:
        config: the policy configuration (features filled in by ``make_policy``).
        dataset_stats: dataset statistics; used to normalize the RAM window table.
        dataset_meta: ``LeRobotDatasetMetadata`` of the training set; when given (``lerobot-train``),
            training windows are gathered from RAM by frame index. Absent at evaluation.
    """

    config_class = LMPConfig
    name = "lmp"

    def __init__(
        self,
        config: LMPConfig,
        dataset_stats: dict[str, dict[str, Tensor]] | None = None,
        dataset_meta: Any | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(config)
        config.validate_features()
        self.config = config
        self.model = LMPNetwork(config)
        # Optimizer steps taken (drives the KL warm-up); a buffer, so checkpoints and resumes keep it.
        self.register_buffer("train_steps", torch.zeros((), dtype=torch.long))
        self._source = (
            GoalWindowSource(config, dataset_meta, dataset_stats) if dataset_meta is not None else None
        )
        self.reset()

    # ----------------------------------------------------------------------------------------- acting
    def reset(self) -> None:
        """Forget the plan, the decoder state and the re-planning clock (lerobot-eval: each rollout)."""
        self._plan: Tensor | None = None
        self._rnn_state: RecurrentState | None = None
        self._steps_since_plan = 0

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        """Next action (B, A), normalized units (the postprocessor unnormalizes).

        Every ``replan_every`` calls (and on the first call after ``reset``) z is drawn afresh from the
        prior p(z | current state, goal) and the decoder state restarts from zeros.

        Args:
            batch: ``observation.state`` (B, 8), ``observation.environment_state`` (B, 11) and
                ``observation.goal`` (B, 19), normalized by the preprocessor; other keys are ignored.
        """
        device = self.model.device
        state = state_input(self.config, batch, window=False).to(device)  # (B, 19)
        goal = goal_input(self.config, batch).to(device)  # (B, G)
        if self._plan is not None and self._plan.shape[0] != state.shape[0]:
            raise ValueError(
                f"batch size changed from {self._plan.shape[0]} to {state.shape[0]} envs without a reset(); "
                "call policy.reset() before acting on a new set of envs"
            )
        if self._plan is None or self._steps_since_plan >= self.config.replan_every:
            prior = self.model.proposal(state, goal)  # over (B, Z)
            self._plan = prior.rsample() if self.config.plan_selection == "sample" else prior.mean  # (B, Z)
            self._rnn_state = self.model.decoder.core.initial_state(state.shape[0], device, state.dtype)
            self._steps_since_plan = 0
        dist, self._rnn_state = self.model.decoder.step(state, goal, self._plan, self._rnn_state)
        self._steps_since_plan += 1
        return dist.select(self.config.action_selection, self.config.temperature)  # (B, A)

    @torch.no_grad()
    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        """One action per env as a chunk of length 1: (B, 1, A). Advances the plan clock like select_action."""
        return self.select_action(batch).unsqueeze(1)

    # --------------------------------------------------------------------------------------- training
    def get_optim_params(self) -> Any:
        return self.parameters()

    def update(self) -> None:
        """Called by lerobot-train after each optimizer step: advances the KL warm-up."""
        self.train_steps += 1

    @property
    def kl_weight(self) -> float:
        """beta at the current step: ramps linearly from 0 to ``kl_beta`` over ``kl_warmup_steps``."""
        warmup = self.config.kl_warmup_steps
        if warmup == 0:
            return self.config.kl_beta
        return self.config.kl_beta * min(1.0, int(self.train_steps) / warmup)

    def forward(self, batch: dict[str, Tensor], reduction: str = "mean") -> tuple[Tensor, dict]:
        """The LMP loss over hindsight-relabelled windows.

        Args:
            batch: either single frames with ``index`` (B,) (the lerobot-train path; windows are cut from
                the RAM table) or windows ``observation.state`` (B, T, 8), ``observation.environment_state``
                (B, T, 11), ``action`` (B, T, 8), optional ``action_is_pad`` (B, T) bool. The goal of a
                window is its state at the last real step.
            reduction: ``"mean"`` (one scalar) or ``"none"`` (B,) per window.

        Returns:
            The loss and logged scalars (``nll`` nats per step, ``kl`` nats per window, ``kl_beta``).
        """
        if reduction not in ("mean", "none"):
            raise ValueError(f"reduction must be 'mean' or 'none', got {reduction!r}")
        windows = self._training_windows(batch)
        outputs = self._forward_training(windows)
        return self._compute_losses(windows, outputs, reduction)

    def _training_windows(self, batch: dict[str, Tensor]) -> TrainingWindows:
        if batch[ACTION].dim() == 3:  # already windowed
            windows = windows_from_batch(self.config, batch)
        elif self._source is None:
            raise RuntimeError(
                "LMP got a batch of single frames but holds no window table: build it with dataset_meta "
                "(lerobot-train does) or pass (B, T, D) windows"
            )
        else:
            windows = self._source.windows(batch)
        device = self.model.device
        return TrainingWindows(
            *(t.to(device) for t in (windows.states, windows.actions, windows.goal, windows.is_pad))
        )

    def _forward_training(self, windows: TrainingWindows) -> LMPOutputs:
        posterior = self.model.recognition(windows.states, windows.actions, windows.lengths)  # over (B, Z)
        prior = self.model.proposal(windows.states[:, 0], windows.goal)  # over (B, Z)
        z = posterior.rsample()  # (B, Z), reparameterized
        actions = self.model.decoder(windows.states, windows.goal, z)  # over (B, T, A)
        return LMPOutputs(posterior=posterior, prior=prior, z=z, actions=actions)

    def _compute_losses(
        self, windows: TrainingWindows, outputs: LMPOutputs, reduction: str
    ) -> tuple[Tensor, dict]:
        nll, nll_per_window = masked_action_nll(outputs.actions, windows.actions, windows.is_pad)  # (), (B,)
        kl_per_window = outputs.posterior.kl_to(outputs.prior)  # (B,)
        beta = self.kl_weight
        info = {
            "nll": nll.item(),
            "kl": kl_per_window.mean().item(),
            "kl_beta": beta,
            "window_len": windows.lengths.float().mean().item(),
        }
        if reduction == "none":
            return nll_per_window + beta * kl_per_window, info
        return nll + beta * kl_per_window.mean(), info


class PlanRecognition(nn.Module):
    """Posterior q(z | tau): a bidirectional RNN over a window's (state, action) pairs -> Gaussian."""

    def __init__(self, config: LMPConfig) -> None:
        super().__init__()
        rnn_cls = nn.LSTM if config.rnn_type == "lstm" else nn.GRU
        self.rnn = rnn_cls(
            config.state_dim + config.action_dim,
            config.posterior_hidden_size,
            num_layers=config.posterior_num_layers,
            batch_first=True,
            bidirectional=True,
        )
        self.head = GaussianHead(2 * config.posterior_hidden_size, config.latent_dim)

    def forward(self, states: Tensor, actions: Tensor, lengths: Tensor) -> DiagonalGaussian:
        """states (B, T, S), actions (B, T, A), lengths (B,) real steps -> posterior over (B, Z).

        Padded steps are excluded (packed sequence): the backward direction starts at the last real step.
        """
        x = torch.cat([states, actions.to(states.dtype)], dim=-1)  # (B, T, S + A)
        packed = pack_padded_sequence(x, lengths.cpu(), batch_first=True, enforce_sorted=False)
        _, final = self.rnn(packed)
        h_n = final[0] if isinstance(final, tuple) else final  # (L * 2, B, H)
        summary = torch.cat([h_n[-2], h_n[-1]], dim=-1)  # (B, 2H): top layer, forward and backward
        return self.head(summary)


class PlanProposal(nn.Module):
    """Prior p(z | s, s_g): an MLP on (state, goal) -> Gaussian."""

    def __init__(self, config: LMPConfig) -> None:
        super().__init__()
        layers: list[nn.Module] = []
        width = config.state_dim + config.goal_dim
        for _ in range(config.prior_num_layers):
            layers += [nn.Linear(width, config.prior_hidden_size), nn.ReLU()]
            width = config.prior_hidden_size
        self.mlp = nn.Sequential(*layers)
        self.head = GaussianHead(width, config.latent_dim)

    def forward(self, state: Tensor, goal: Tensor) -> DiagonalGaussian:
        """state (B, S), goal (B, G) -> prior over (B, Z)."""
        return self.head(self.mlp(torch.cat([state, goal], dim=-1)))  # (B, S + G) -> (B, Z)


class LMPNetwork(nn.Module):
    """The three LMP modules: plan recognition, plan proposal, plan-conditioned decoder."""

    def __init__(self, config: LMPConfig) -> None:
        super().__init__()
        self.recognition = PlanRecognition(config)
        self.proposal = PlanProposal(config)
        self.decoder = GoalConditionedDecoder(config, latent_dim=config.latent_dim)

    @property
    def device(self) -> torch.device:
        return self.decoder.head.proj.weight.device
