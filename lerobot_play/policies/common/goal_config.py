"""Configuration shared by the goal-conditioned play policies (LMP and GCBC); not a registered type.

``LMPConfig`` (type ``lmp``) and ``GCBCConfig`` (type ``gcbc``) subclass :class:`GoalConditionedConfig`
and add only their own fields: GCBC is LMP's decoder without a latent plan, so the two share the
decoder, the goal, the training windows, acting and the optimizer preset. Every field is a
``--policy.<field>=...`` flag of ``lerobot-train``.
"""

from __future__ import annotations

from dataclasses import dataclass

from lerobot.configs import NormalizationMode
from torch import Tensor

from lerobot_play.config_checks import config_check
from lerobot_play.policies.common.discretized_logistic import SELECTION_MODES
from lerobot_play.policies.common.feedforward import DECODER_TYPES
from lerobot_play.policies.common.gaussian_head import ACTION_HEADS
from lerobot_play.policies.common.goals import GOAL_SPACES, encode_input, input_goal_dim, input_state_dim
from lerobot_play.policies.common.play_config import PlayPolicyConfig
from lerobot_play.policies.common.recurrent import RNN_TYPES
from lerobot_play.policies.common.relabelling import GOAL_RELABELLINGS
from lerobot_play.policies.common.state_encoding import STATE_ENCODINGS


def goal_normalization() -> dict[str, NormalizationMode]:
    """Both state inputs pass the normalizer unchanged (the policy encodes raw states with fixed physical
    scales, :mod:`~lerobot_play.policies.common.state_encoding`); ``MIN_MAX`` for the action."""
    return {
        "STATE": NormalizationMode.IDENTITY,
        "ENV": NormalizationMode.IDENTITY,
        "ACTION": NormalizationMode.MIN_MAX,
    }


def raw_normalization() -> dict[str, NormalizationMode]:
    """Mean/std for both state inputs (``state_encoding="raw"``), ``MIN_MAX`` for the action."""
    return {
        "STATE": NormalizationMode.MEAN_STD,
        "ENV": NormalizationMode.MEAN_STD,
        "ACTION": NormalizationMode.MIN_MAX,
    }


@dataclass
class GoalConditionedConfig(PlayPolicyConfig):
    """Fields of a goal-conditioned recurrent play policy pi(a_t | s_t, s_g[, z]).

    Args:
        normalization_mapping: normalization per feature type; ``ACTION`` must stay ``MIN_MAX`` (the
            action bins span each dimension's dataset ``[min, max]``). The goal uses the state's stats.
            Unset (None), it follows ``state_encoding``: ``IDENTITY`` for ``STATE`` and ``ENV`` with the
            continuous encoding (which must read raw states), ``MEAN_STD`` with ``"raw"``.
        state_encoding: how the 19-D state (and goal) enters the networks. ``"continuous"`` (default):
            end-effector and block orientations as rotation features with the block's symmetric poses
            folded, positions in decimetres, fingers and fixtures by their travel; 26 features, no dataset
            statistics (:mod:`~lerobot_play.policies.common.state_encoding`). ``"raw"``: the paper's
            normalized 19-D state (Euler angles that wrap, a button normalized by its 0.6 mm play std).
        goal_space: ``"full"`` (19-D goal: robot 8 + environment 11, LfP) or ``"env"`` (the 11
            environment dims only, the arm pose is left free).
        decoder_type: ``"rnn"`` (paper: a recurrent decoder of ``rnn_type`` cells) or ``"mlp"`` (not in the
            paper: ``decoder_num_layers`` ReLU layers that read each step on its own, no memory; see
            :mod:`~lerobot_play.policies.common.feedforward`). ``replan_every`` then only matters for
            LMP's plan; ``input_skip_size`` must be 0 (the decoder is already feed-forward).
        rnn_type: decoder cell, ``"lstm"`` (paper) or ``"gru"`` (``decoder_type="rnn"``).
        decoder_num_layers: stacked decoder layers (paper-size: 2).
        decoder_hidden_size: units per decoder layer (paper-size: 2048; CPU-size: 256).
        action_head: ``"logistic"`` (paper: a mixture of discretized logistics per action dimension) or
            ``"gaussian"`` (not in the paper: one Gaussian of fixed std ``action_std`` per dimension, i.e. a
            squared-error loss, which learns the mean far faster at CPU budgets; see
            :mod:`~lerobot_play.policies.common.gaussian_head`).
        action_std: the fixed std of the ``"gaussian"`` head, in normalized action units (the actions span
            [-1, 1]); it scales the NLL against LMP's KL term and sets the spread of sampled actions.
        num_mixture_components: logistic components per action dimension (paper: 10; ``"logistic"`` head).
        num_action_bins: bins per action dimension (paper: 256).
        log_scale_min: lower clamp on each component's log-scale (PixelCNN++: -7).
        input_clip: normalized state and goal inputs are clipped to ``[-input_clip, input_clip]``.
        window_min_length: shortest training window in steps (Play-BC: 32; MCIL: 16).
        window_max_length: longest training window in steps (Play-BC: 64; MCIL: 32). A window that would
            run past its episode's end is cut there; its goal is its last real step.
        goal_relabelling: which later state a training window is relabelled with
            (:mod:`~lerobot_play.policies.common.relabelling`). ``"attempts"`` (default, not in the paper):
            windows start inside the operator's successful task attempts (the dataset's ``behaviour`` and
            ``attempt_index`` columns) and their goal is that attempt's success state, at most
            ``max_goal_ahead`` steps on; the window is cut there. ``"attempts_or_window_end"``: attempt goals for
            windows that start inside a successful attempt, the paper's goal for all others (every frame
            trains, so cloned and random play count). ``"window_end"``: the paper's hindsight
            relabelling (the window's last real step), also what data without attempts (cloned or random
            play) gets. Goals at the peak of the next scene change, found from the states alone, did worse
            than the paper's (experiments/goal_recipe).
        max_goal_ahead: the farthest a relabelled goal may lie ahead of a window's first frame (240 = the
            eval episode's length).
        drop_n_last_frames: frames at the end of each episode that never start a window. Unset (None), it
            becomes ``window_min_length - 1`` (31 by default), so every window holds at least
            ``window_min_length`` real steps; set 0 to start windows everywhere (then short
            end-of-episode windows occur).
        replan_every: acting: every this many ``select_action`` calls the policy re-plans (LMP: a new z
            from the prior given the current state and goal) and restarts its decoder state, as every
            training window starts from a zero state (paper: 32 steps, ~1 Hz at 30 Hz).
        action_selection: ``"sample"`` (default), ``"mode"`` or ``"mean"`` of the action mixture.
        temperature: action sampling temperature (> 0).
        optimizer_lr: Adam learning rate (LfP: 2e-4).
        optimizer_betas: Adam betas.
        optimizer_weight_decay: Adam weight decay.
        optimizer_grad_clip_norm: gradient-norm clip applied by ``lerobot-train``.
    """

    n_obs_steps: int = 1
    normalization_mapping: dict[str, NormalizationMode] | None = None

    # Goal and state inputs.
    goal_space: str = "full"
    state_encoding: str = "continuous"

    # Decoder pi(a_t | s_t, s_g[, z]).
    decoder_type: str = "rnn"
    rnn_type: str = "lstm"
    decoder_num_layers: int = 2
    decoder_hidden_size: int = 2048
    action_head: str = "logistic"
    action_std: float = 0.1
    num_mixture_components: int = 10
    num_action_bins: int = 256
    log_scale_min: float = -7.0
    input_clip: float = 10.0

    # Training windows (hindsight relabelled).
    goal_relabelling: str = "attempts"
    max_goal_ahead: int = 240
    window_min_length: int = 32
    window_max_length: int = 64
    drop_n_last_frames: int | None = None

    # Acting.
    replan_every: int = 32
    action_selection: str = "sample"
    temperature: float = 1.0

    optimizer_lr: float = 2e-4
    optimizer_betas: tuple[float, float] = (0.9, 0.999)
    optimizer_weight_decay: float = 0.0
    optimizer_grad_clip_norm: float = 10.0

    @config_check
    def __post_init__(self) -> None:
        self._check_choice("state_encoding", self.state_encoding, STATE_ENCODINGS)
        if self.normalization_mapping is None:
            continuous = self.state_encoding == "continuous"
            self.normalization_mapping = goal_normalization() if continuous else raw_normalization()
        super().__post_init__()
        self._check_choice("goal_space", self.goal_space, GOAL_SPACES)
        self._check_choice("goal_relabelling", self.goal_relabelling, GOAL_RELABELLINGS)
        self._check("max_goal_ahead", self.max_goal_ahead >= 1, ">= 1")
        self._check_choice("decoder_type", self.decoder_type, DECODER_TYPES)
        self._check_choice("rnn_type", self.rnn_type, RNN_TYPES)
        self._check_choice("action_head", self.action_head, ACTION_HEADS)
        self._check_choice("action_selection", self.action_selection, SELECTION_MODES)
        self._check_input_skip()
        if self.decoder_type == "mlp" and self.input_skip_size:
            raise ValueError(
                f"{type(self).__name__}.input_skip_size={self.input_skip_size} with decoder_type='mlp': expected "
                "0 (the skip is a feed-forward path around a recurrent core; an MLP decoder has none)"
            )
        positive_ints = (
            "decoder_num_layers",
            "decoder_hidden_size",
            "num_mixture_components",
            "window_min_length",
            "replan_every",
        )
        for name in positive_ints:
            self._check(name, getattr(self, name) >= 1, ">= 1")
        self._check("num_action_bins", self.num_action_bins >= 2, ">= 2")
        self._check(
            "window_max_length",
            self.window_max_length >= self.window_min_length,
            f">= window_min_length ({self.window_min_length})",
        )
        for name in ("temperature", "optimizer_lr", "input_clip", "action_std"):
            self._check(name, getattr(self, name) > 0, "> 0")
        if self.drop_n_last_frames is None:
            self.drop_n_last_frames = self.window_min_length - 1
        self._check("drop_n_last_frames", self.drop_n_last_frames >= 0, ">= 0")
        if self.state_encoding == "continuous":
            for kind in ("STATE", "ENV"):
                mode = self.normalization_mapping.get(kind)
                if mode is not NormalizationMode.IDENTITY:
                    raise ValueError(
                        f"{type(self).__name__}.normalization_mapping['{kind}'] must be IDENTITY with "
                        f"state_encoding='continuous' (the encoding reads raw states), got {mode}"
                    )
        action_mode = self.normalization_mapping.get("ACTION")
        if action_mode is not NormalizationMode.MIN_MAX:
            raise ValueError(
                f"{type(self).__name__}.normalization_mapping['ACTION'] must be MIN_MAX (the action bins span "
                f"the dataset's [min, max]), got {action_mode}"
            )

    def _check(self, name: str, ok: bool, expected: str) -> None:
        if not ok:
            raise ValueError(f"{type(self).__name__}.{name} must be {expected}, got {getattr(self, name)!r}")

    def encode_states(self, states: Tensor) -> Tensor:
        """The networks' state input (..., S) of (..., 19) states as the preprocessor leaves them."""
        return encode_input(states, self.state_encoding, self.input_clip)

    @property
    def input_state_dim(self) -> int:
        """Width of the networks' state input: 26 (continuous encoding) or 19 (raw)."""
        return input_state_dim(self.state_encoding)

    @property
    def state_delta_dim(self) -> int:
        """Width of the state-change input: the state input's with ``state_delta_input``, else 0."""
        return self.input_state_dim if self.state_delta_input else 0

    @property
    def goal_dim(self) -> int:
        """Width of the goal input: 26 / 15 (continuous, full / env) or 19 / 11 (raw)."""
        return input_goal_dim(self.goal_space, self.state_encoding)
