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

from lerobot_play.datasets.features import ACTION
from lerobot_play.policies.common.config_type import check_config_type
from lerobot_play.policies.common.discretized_logistic import DiscretizedLogisticMixture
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
        check_config_type(LMPPolicy, config)
        super().__init__(config)
        config.validate_features()
        self.config = config
        self.model = LMPNetwork(config)
        # Optimizer steps taken (drives the KL warm-up); a buffer, so checkpoints and resumes keep it.
        self.register_buffer("train_steps", torch.zeros((), dtype=torch.long))
        self._source = (
            GoalWindowSource(config, dataset_meta, dataset_stats) if dataset_meta is not None else None
        )
        if self._source is not None:
            fit_state_delta(
                self.model.decoder.delta, self._source.table, config.state_keys, config.encode_states
            )
        self._previous = PreviousState()
        self._goal_input = GoalInputCache()
        self.reset()

    @property
    def window_source(self) -> GoalWindowSource | None:
        """The training set in RAM from which ``forward`` cuts its relabelled windows
        (:class:`~lerobot_play.policies.common.goal_policy.GoalWindowSource`); None when built without
        ``dataset_meta`` (a checkpoint loaded for acting)."""
        return self._source

    # ----------------------------------------------------------------------------------------- acting
    def reset(self) -> None:
        """Forget the plan, the decoder state and the re-planning clock (lerobot-eval: each rollout)."""
        self._plan: Tensor | None = None
        self._rnn_state: RecurrentState | None = None
        self._plan_goal: Tensor | None = None  # (B, G) goal of the last call
        self._steps_since_plan = 0
        self._previous.reset()
        self._goal_input.clear()

    def _replan_where_goal_changed(self, state: Tensor, goal: Tensor) -> None:
        """Envs whose goal differs from the last call's (a chain moved on to its next subgoal) get a fresh
        plan from the prior and a zero decoder state at once; the others keep theirs (and the clock)."""
        plan, rnn_state, plan_goal = self._plan, self._rnn_state, self._plan_goal
        if plan is None or rnn_state is None or plan_goal is None:
            raise RuntimeError("LMPPolicy: no plan to keep yet (select_action plans on its first call)")
        changed = (goal != plan_goal).any(dim=-1)  # (B,)
        if not bool(changed.any()):
            return
        prior = self.model.proposal(state[changed], goal[changed])  # over (b, Z)
        fresh = prior.rsample() if self.config.plan_selection == "sample" else prior.mean  # (b, Z)
        self._plan = plan.clone()
        self._plan[changed] = fresh
        self._rnn_state = tuple(
            s.clone().index_fill_(1, changed.nonzero().squeeze(1), 0.0) for s in rnn_state
        )

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        """Next action (B, A), normalized units (the postprocessor unnormalizes).

        Every ``replan_every`` calls (and on the first call after ``reset``) z is drawn afresh from the
        prior p(z | current state, goal) and the decoder state restarts from zeros; an env whose goal
        changed since the last call (chains: the next subgoal) re-plans the same way at once.

        Args:
            batch: ``observation.state`` (B, 8), ``observation.environment_state`` (B, 11) and
                ``observation.goal`` (B, 19), normalized by the preprocessor; other keys are ignored.
        """
        device = self.model.device
        state = state_input(self.config, batch, window=False).to(device)  # (B, 19)
        goal = self._goal_input(self.config, batch).to(device)  # (B, G)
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
        else:
            self._replan_where_goal_changed(state, goal)
        self._plan_goal = goal.clone()  # (B, G)
        delta = self._previous.delta(self.model.decoder.delta, state)  # (B, 19) or None
        if self._rnn_state is None:  # set with the plan above
            raise RuntimeError("LMPPolicy: no decoder state after planning")
        dist, self._rnn_state = self.model.decoder.step(state, goal, self._plan, self._rnn_state, delta)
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

    @recurrent_autocast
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
        return windows.to(self.model.device)

    def _forward_training(self, windows: TrainingWindows) -> LMPOutputs:
        posterior = self.model.recognition(windows.states, windows.actions, windows.lengths)  # over (B, Z)
        prior = self.model.proposal(windows.states[:, 0], windows.goal)  # over (B, Z)
        z = posterior.rsample()  # (B, Z), reparameterized
        actions = self.model.decoder(windows.states, windows.goal, z, windows.previous)  # over (B, T, A)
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


def reverse_real_steps(x: Tensor, lengths: Tensor) -> Tensor:
    """Reverse each window's real steps in time, leaving its padded tail in place.

    Args:
        x: (B, T, D) windows.
        lengths: (B,) real steps of each window.

    Returns:
        (B, T, D) with ``out[b, t] = x[b, lengths[b] - 1 - t]`` for ``t < lengths[b]``, else ``x[b, t]``.
        It is its own inverse.
    """
    steps = torch.arange(x.shape[1], device=x.device).unsqueeze(0)  # (1, T)
    lengths = lengths.to(x.device).unsqueeze(1)  # (B, 1)
    index = torch.where(steps < lengths, lengths - 1 - steps, steps)  # (B, T)
    return x.gather(1, index.unsqueeze(-1).expand(-1, -1, x.shape[2]))  # (B, T, D)


class PlanRecognition(nn.Module):
    """Posterior q(z | tau): a bidirectional RNN over a window's (state, action) pairs -> Gaussian.

    Each layer runs a forward and a backward RNN over the *real* steps of every window (the backward
    one over the time-reversed real steps), and feeds both outputs to the next layer; padded steps never
    reach a real step's output. This is what a packed bidirectional ``nn.LSTM`` computes, without packed
    sequences, which are 5x slower on CPU here (perf-notes style measurement in docs/lmp.md).
    """

    def __init__(self, config: LMPConfig) -> None:
        super().__init__()
        rnn_cls = nn.LSTM if config.rnn_type == "lstm" else nn.GRU
        hidden = config.posterior_hidden_size
        sizes = [config.input_state_dim + config.action_dim] + [2 * hidden] * (
            config.posterior_num_layers - 1
        )
        self.forward_rnns = nn.ModuleList(rnn_cls(size, hidden, batch_first=True) for size in sizes)
        self.backward_rnns = nn.ModuleList(rnn_cls(size, hidden, batch_first=True) for size in sizes)
        self.head = GaussianHead(2 * hidden, config.latent_dim)

    def forward(self, states: Tensor, actions: Tensor, lengths: Tensor) -> DiagonalGaussian:
        """states (B, T, S), actions (B, T, A), lengths (B,) real steps -> posterior over (B, Z)."""
        x = torch.cat([states, actions.to(states.dtype)], dim=-1)  # (B, T, S + A)
        for forward_rnn, backward_rnn in zip(self.forward_rnns, self.backward_rnns, strict=True):
            fwd, _ = forward_rnn(x)  # (B, T, H)
            bwd, _ = backward_rnn(reverse_real_steps(x, lengths))  # (B, T, H), reversed time
            x = torch.cat([fwd, reverse_real_steps(bwd, lengths)], dim=-1)  # (B, T, 2H), forward time
        last = (lengths.to(x.device) - 1).view(-1, 1, 1).expand(-1, 1, fwd.shape[2])  # (B, 1, H)
        fwd_final = fwd.gather(1, last).squeeze(1)  # (B, H): forward RNN after the last real step
        bwd_final = bwd.gather(1, last).squeeze(1)  # (B, H): backward RNN after reaching step 0
        return self.head(torch.cat([fwd_final, bwd_final], dim=-1))  # over (B, Z)


class PlanProposal(nn.Module):
    """Prior p(z | s, s_g): an MLP on (state, goal) -> Gaussian."""

    def __init__(self, config: LMPConfig) -> None:
        super().__init__()
        layers: list[nn.Module] = []
        width = config.input_state_dim + config.goal_dim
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
