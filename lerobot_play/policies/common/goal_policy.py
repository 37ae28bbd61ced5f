"""Building blocks shared by the LMP and GCBC policies: goal-relabelled training windows, inputs, decoder.

- :class:`GoalWindowSource`: the RAM :class:`~lerobot_play.policies.common.windows.FrameTable` of the
  training set (normalized once with the stock normalizer and the dataset stats) turned into
  hindsight-relabelled :class:`TrainingWindows`: a random 32-64-step window starting at each sampled
  frame, and the state at its last *real* step as its goal.
- :func:`state_input` / :func:`goal_input`: the (B[, T], 19) state and (B, G) goal tensors of a batch,
  with shape checks that name the key; :class:`GoalInputCache` encodes an eval's goal once per goal.
- :class:`GoalConditionedDecoder`: pi(a_t | s_t, s_g[, z]), a recurrent core (shared with Play-BC) over
  ``[s_t, s_g, z]`` and the shared mixture-of-discretized-logistics head. GCBC is this decoder with
  ``latent_dim = 0``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch
from torch import Tensor, nn

from lerobot_play.datasets.features import ACTION, OBS_GOAL
from lerobot_play.policies.common.decoding import decode_step, decode_window, head_input_size
from lerobot_play.policies.common.discretized_logistic import (
    DiscretizedLogisticHead,
    DiscretizedLogisticMixture,
)
from lerobot_play.policies.common.feedforward import make_decoder_core
from lerobot_play.policies.common.gaussian_head import FixedScaleGaussian, GaussianHead
from lerobot_play.policies.common.goal_config import GoalConditionedConfig
from lerobot_play.policies.common.goals import encode_input, goal_from_input, hindsight_goal, last_real_step
from lerobot_play.policies.common.input_skip import make_input_skip
from lerobot_play.policies.common.recurrent import RecurrentState
from lerobot_play.policies.common.relabelling import redraw_starts, relabelled_goal_rows
from lerobot_play.policies.common.state_delta import StateDelta
from lerobot_play.policies.common.training_table import check_table_matches, load_frame_table
from lerobot_play.policies.common.windows import INDEX_KEY, PAD_MASK_KEY, WindowBatch

ActionDistribution = DiscretizedLogisticMixture | FixedScaleGaussian
"""What a goal decoder's head returns: ``log_prob(x)`` (..., A) and ``select(mode, temperature)``."""


@dataclass
class TrainingWindows:
    """Hindsight-relabelled training windows (all normalized).

    Attributes:
        states: (B, T, 19) states; padded slots repeat the last real step.
        actions: (B, T, A) actions.
        goal: (B, G) each window's goal (goal-space dims): the state at its last real step, or its
            relabelled goal (``goal_relabelling``).
        is_pad: (B, T) bool, True on padded slots (never in the loss).
        previous: (B, 19) the state before each window's first step in its episode (its first state
            where the window starts the episode, or where no earlier frame is known).
    """

    states: Tensor
    actions: Tensor
    goal: Tensor
    is_pad: Tensor
    previous: Tensor

    @property
    def lengths(self) -> Tensor:
        """(B,) number of real steps of each window."""
        return (~self.is_pad).sum(dim=1)

    def to(self, device: torch.device) -> TrainingWindows:
        """The same windows on ``device``."""
        return TrainingWindows(
            *(t.to(device) for t in (self.states, self.actions, self.goal, self.is_pad, self.previous))
        )


def state_input(config: GoalConditionedConfig, batch: dict[str, Tensor], window: bool) -> Tensor:
    """The two state inputs as the network's state input (B, S) or, with ``window``, (B, T, S): their
    continuous encoding (``state_encoding="continuous"``, S = 26) or the normalized 19-D state, clipped."""
    ndim = 3 if window else 2
    parts = []
    for key, width in config.state_dims.items():
        if key not in batch:
            raise KeyError(f"{config.type} needs {key!r} in the batch; got keys {sorted(batch)}")
        value = batch[key]
        if value.dim() != ndim or value.shape[-1] != width:
            expected = f"(B, T, {width})" if window else f"(B, {width})"
            raise ValueError(f"{key!r} has shape {tuple(value.shape)}; expected {expected} for {config.type}")
        parts.append(value)
    x = torch.cat(parts, dim=-1).float()  # (B, [T,] 19)
    return encode_input(x, config.state_encoding, config.input_clip)  # (B, [T,] S)


def goal_input(config: GoalConditionedConfig, batch: dict[str, Tensor]) -> Tensor:
    """The eval-time goal input (B, G) from ``observation.goal`` (B, 19), encoded as the state is.

    Raises:
        KeyError: when the batch has no goal (the env must expose the obs key ``goal``).
        ValueError: when the goal is not (B, 19).
    """
    if OBS_GOAL not in batch:
        raise KeyError(
            f"{config.type} acts towards a goal: the batch needs {OBS_GOAL!r} (B, {config.state_dim}), which "
            f"lerobot-eval builds from the env observation key 'goal'; got keys {sorted(batch)}"
        )
    goal = batch[OBS_GOAL]
    if goal.dim() != 2 or goal.shape[-1] != config.state_dim:
        raise ValueError(f"{OBS_GOAL!r} has shape {tuple(goal.shape)}; expected (B, {config.state_dim})")
    x = encode_input(goal.float(), config.state_encoding, config.input_clip)  # (B, S)
    return goal_from_input(x, config.goal_space, config.state_encoding)  # (B, G)


class GoalInputCache:
    """:func:`goal_input` of the last batch, computed again only when the raw goal changes.

    An episode's goal is fixed (a chain's changes at each subgoal), so the policies encode it once per goal
    instead of at every step: the same numbers (the same function of the same tensor), for half the
    encoding work of an eval step. :meth:`clear` at each rollout start.
    """

    def __init__(self) -> None:
        self._raw: Tensor | None = None  # (B, 19) the goal as the preprocessor left it
        self._encoded: Tensor | None = None  # (B, G)

    def clear(self) -> None:
        self._raw = self._encoded = None

    def __call__(self, config: GoalConditionedConfig, batch: dict[str, Tensor]) -> Tensor:
        raw = batch.get(OBS_GOAL)
        cached, encoded = self._raw, self._encoded
        if raw is not None and cached is not None and encoded is not None and _same(raw, cached):
            return encoded
        encoded = goal_input(config, batch)  # raises for a missing or misshapen goal
        self._raw, self._encoded = (None if raw is None else raw.clone()), encoded
        return encoded


def _same(a: Tensor, b: Tensor) -> bool:
    return a.shape == b.shape and a.dtype == b.dtype and a.device == b.device and torch.equal(a, b)


def windows_from_batch(config: GoalConditionedConfig, batch: dict[str, Tensor]) -> TrainingWindows:
    """Relabel a batch that already holds (B, T, D) windows (optional ``action_is_pad`` (B, T))."""
    actions = batch[ACTION]  # (B, T, A)
    is_pad = batch.get(PAD_MASK_KEY)
    if is_pad is None:
        is_pad = torch.zeros(actions.shape[:2], dtype=torch.bool, device=actions.device)
    is_pad = is_pad.to(actions.device, torch.bool)
    states = state_input(config, batch, window=True)  # (B, T, 19)
    goal = goal_from_input(last_real_step(states, is_pad), config.goal_space, config.state_encoding)  # (B, G)
    return TrainingWindows(
        states=states, actions=actions.float(), goal=goal, is_pad=is_pad, previous=states[:, 0]
    )


class GoalWindowSource:
    """Hindsight-relabelled windows gathered from the training set held in RAM.

    Args:
        config: the policy config (features, windows, goal space, device).
        dataset_meta: ``LeRobotDatasetMetadata`` of the training set (``lerobot-train`` passes it).
        dataset_stats: the dataset stats the preprocessor normalizes with.
    """

    def __init__(self, config: GoalConditionedConfig, dataset_meta: Any, dataset_stats: dict | None) -> None:
        self.config = config
        self.goal_rows: Tensor | None = None  # (N,) table row of each frame's relabelled goal, -1: none
        self._starts: Tensor | None = None  # rows where windows may start ("attempts")

        def relabel(table) -> None:
            self.goal_rows = relabelled_goal_rows(
                config.goal_relabelling, dataset_meta, table, config.state_keys, config.max_goal_ahead
            )

        on_raw = None if config.goal_relabelling == "window_end" else relabel
        self.table = load_frame_table(config, dataset_meta, dataset_stats, on_raw)
        if self.goal_rows is not None:
            self.goal_rows = self.goal_rows.to(self.table.episode_end.device)
            if config.goal_relabelling == "attempts":
                self._starts = torch.nonzero(self.goal_rows >= 0).squeeze(1)

    def gather(
        self, index: Tensor, generator: torch.Generator | None = None
    ) -> tuple[WindowBatch, Tensor | None]:
        """The normalized table windows for start frames ``index`` (B,), before relabelling into inputs.

        With ``goal_relabelling="attempts"`` a start outside every successful attempt is redrawn among the
        frames inside one; a window is cut at its relabelled goal.

        Returns:
            The windows, and the (B,) bool mask of the starts kept as given (None: all kept).
        """
        cfg, kept = self.config, None
        if self._starts is not None:  # windows start only inside successful attempts
            if self.goal_rows is None:  # __init__ sets _starts from goal_rows
                raise RuntimeError("attempt starts without relabelled goal rows")
            index, kept = redraw_starts(
                index, self.goal_rows, self._starts, self.table.first_index, generator
            )
        win = self.table.windows(
            index, cfg.window_min_length, cfg.window_max_length, generator, self.goal_rows
        )
        return win, kept

    def windows(self, batch: dict[str, Tensor], generator: torch.Generator | None = None) -> TrainingWindows:
        """Windows starting at the batch's frames ``index`` (B,), each relabelled with a later state of its episode:
        its relabelled goal (``goal_relabelling``) or its last real state."""
        if INDEX_KEY not in batch:
            raise KeyError(f"{self.config.type} training batch needs the absolute frame index {INDEX_KEY!r}")
        cfg = self.config
        win, kept = self.gather(batch[INDEX_KEY], generator)
        first = {key: value[:, 0] for key, value in win.values.items()}
        if kept is not None:  # only the sampler's own frames can be checked against its batch
            kept_cpu = kept.cpu()
            batch = {key: value[kept_cpu] for key, value in batch.items() if key in first}
            first = {key: value[kept] for key, value in first.items()}
        check_table_matches(cfg.type, batch, first)
        states = state_input(cfg, win.values, window=True)  # (B, T, 19)
        goal = hindsight_goal(win.goal, cfg.goal_space, cfg.state_encoding, cfg.input_clip)  # (B, G)
        previous = state_input(cfg, win.previous, window=False)  # (B, 19)
        return TrainingWindows(
            states=states, actions=win.values[ACTION], goal=goal, is_pad=win.is_pad, previous=previous
        )


def masked_action_nll(dist: ActionDistribution, actions: Tensor, is_pad: Tensor) -> tuple[Tensor, Tensor]:
    """Action NLL summed over action dims, averaged over real steps.

    Args:
        dist: the decoder's mixture over (B, T, A).
        actions: (B, T, A) normalized actions.
        is_pad: (B, T) bool padding mask.

    Returns:
        The scalar mean over all real steps of the batch, and the (B,) mean over each window's real steps.
    """
    nll = -dist.log_prob(actions).sum(dim=-1)  # (B, T)
    valid = (~is_pad).to(nll.dtype)  # (B, T)
    per_window = (nll * valid).sum(dim=1) / valid.sum(dim=1).clamp_min(1.0)  # (B,)
    return (nll * valid).sum() / valid.sum().clamp_min(1.0), per_window


class GoalConditionedDecoder(nn.Module):
    """pi(a_t | s_t, s_g, z): a recurrent core over ``[s_t, s_g, z]`` and a discretized-logistic head.

    With ``decoder_type="mlp"`` the core is a per-step MLP instead (:mod:`~lerobot_play.policies.common.feedforward`).

    With ``state_delta_input`` the core reads ``[s_t, s_g, z, delta_t]`` and the head ``[h_t, delta_t]``; with
    ``input_skip_size`` the head also reads an MLP of the core's input.

    Args:
        config: decoder sizes, goal space and action head settings.
        latent_dim: width of the plan ``z`` (0: no plan, GCBC).
    """

    def __init__(self, config: GoalConditionedConfig, latent_dim: int = 0) -> None:
        super().__init__()
        self.latent_dim = latent_dim
        delta_dim = config.state_delta_dim
        self.delta = StateDelta(config.input_state_dim, config.input_clip) if delta_dim else None
        input_size = config.input_state_dim + config.goal_dim + latent_dim + delta_dim
        self.core = make_decoder_core(
            config.decoder_type,
            input_size,
            config.decoder_hidden_size,
            config.decoder_num_layers,
            config.rnn_type,
        )
        self.skip = make_input_skip(input_size, config.input_skip_size)
        self.head = make_action_head(
            config, head_input_size(config.decoder_hidden_size, self.delta, self.skip)
        )

    def _inputs(self, states: Tensor, goal: Tensor, z: Tensor | None) -> Tensor:
        """[s, s_g, z] with the goal and plan broadcast over any time axis of ``states``."""
        extra = [goal] if z is None else [goal, z]
        if (z is None) != (self.latent_dim == 0):
            raise ValueError(
                f"decoder built with latent_dim={self.latent_dim} got z={'None' if z is None else 'a plan'}"
            )
        if states.dim() == 3:
            extra = [e.unsqueeze(1).expand(-1, states.shape[1], -1) for e in extra]
        return torch.cat([states, *extra], dim=-1)  # (B, [T,] S + G + Z)

    def forward(
        self, states: Tensor, goal: Tensor, z: Tensor | None = None, previous: Tensor | None = None
    ) -> ActionDistribution:
        """Teacher-forced over a window from a zero state: states (B, T, S), goal (B, G), z (B, Z).

        ``previous`` (B, S) is the state before each window (``state_delta_input``; None: zero change at
        t = 0).
        """
        inputs = self._inputs(states, goal, z)  # (B, T, S + G + Z)
        return decode_window(self.core, self.head, self.delta, inputs, states, previous, self.skip)

    def step(
        self,
        state: Tensor,
        goal: Tensor,
        z: Tensor | None,
        rnn_state: RecurrentState,
        delta: Tensor | None = None,
    ) -> tuple[ActionDistribution, RecurrentState]:
        """One acting step: state (B, S), goal (B, G), z (B, Z), state change (B, S) -> mixture over
        (B, A) and the new RNN state."""
        inputs = self._inputs(state, goal, z)
        return decode_step(self.core, self.head, self.delta, inputs, delta, rnn_state, self.skip)


def make_action_head(
    config: GoalConditionedConfig, in_features: int
) -> DiscretizedLogisticHead | GaussianHead:
    """The decoder's action head: the paper's discretized-logistic mixture, or ``action_head="gaussian"``."""
    if config.action_head == "gaussian":
        return GaussianHead(in_features, config.action_dim, config.action_std)
    return DiscretizedLogisticHead(
        in_features,
        config.action_dim,
        config.num_mixture_components,
        num_bins=config.num_action_bins,
        log_scale_min=config.log_scale_min,
    )
