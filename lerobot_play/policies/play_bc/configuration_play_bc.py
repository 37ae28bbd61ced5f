"""Configuration of Play-BC, the unconditional play policy pi(a_t | s_t) of Dinyari, Sermanet & Lynch.

Registered with LeRobot as policy type ``play_bc`` (``lerobot-train --policy.type=play_bc``). Every field
is a ``--policy.<field>=...`` flag. Paper defaults: a 2 x 2048 LSTM over the 19-D state, a mixture of
discretized logistics over 256 bins per action dimension, windows of 32-64 steps, Adam at lr 2e-4.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lerobot.configs import FeatureType, NormalizationMode, PreTrainedConfig
from lerobot.optim import AdamConfig

from lerobot_play.datasets.features import ACTION, OBS_ENV_STATE, OBS_STATE
from lerobot_play.policies.common.discretized_logistic import SELECTION_MODES
from lerobot_play.policies.common.recurrent import RNN_TYPES

DTYPES = ("float32", "bfloat16", "float16")


def _default_normalization() -> dict[str, NormalizationMode]:
    return {
        "STATE": NormalizationMode.MEAN_STD,
        "ENV": NormalizationMode.MEAN_STD,
        # The action head's 256 bins span [-1, 1] = [min, max] of the dataset's actions: keep MIN_MAX.
        "ACTION": NormalizationMode.MIN_MAX,
    }


@PreTrainedConfig.register_subclass("play_bc")
@dataclass
class PlayBCConfig(PreTrainedConfig):
    """Play-BC: a recurrent policy over the full state with a discretized-logistic mixture head.

    Args:
        normalization_mapping: normalization per feature type. ``ACTION`` must stay ``MIN_MAX``: it maps
            each action dimension's dataset ``[min, max]`` onto the head's bin range ``[-1, 1]``.
        rnn_type: recurrent cell, ``"lstm"`` (paper) or ``"gru"``.
        rnn_num_layers: stacked recurrent layers (paper: 2).
        rnn_hidden_size: units per recurrent layer (paper: 2048; 256 is the CPU size).
        num_mixture_components: logistic components per action dimension.
        num_action_bins: bins per action dimension (paper: 256, i.e. 8-bit actions).
        log_scale_min: lower clamp on each component's log-scale (PixelCNN++ uses -7).
        input_clip: normalized state inputs are clipped to ``[-input_clip, input_clip]`` so a dimension
            that was constant in the data (std ~ 0) cannot blow up the network at run time.
        window_min_length: shortest training window, in steps (paper: 32).
        window_max_length: longest training window, in steps (paper: 64). A window that would run past
            its episode's end is cut there and padded; padded steps never enter the loss.
        action_selection: ``"sample"`` (default, as for generating cloned play), ``"mode"`` (the most
            probable bin of each dimension, deterministic) or ``"mean"`` (the mixture mean, deterministic).
        temperature: sampling temperature (> 0): divides the mixture logits and multiplies the logistic
            scales; 1 samples the learned distribution.
        dtype: training precision picked up by ``lerobot-train`` (Accelerate mixed precision):
            ``"float32"``, or ``"bfloat16"`` autocast (about 2x faster on CPUs with AMX); weights stay fp32.
        drop_n_last_frames: frames at the end of every episode that never start a window (0: windows start
            at every frame, as in the paper).
        optimizer_lr: Adam learning rate (paper / LfP: 2e-4).
        optimizer_betas: Adam betas.
        optimizer_weight_decay: Adam weight decay.
        optimizer_grad_clip_norm: gradient-norm clip applied by ``lerobot-train``.
    """

    # Inputs / outputs.
    n_obs_steps: int = 1
    normalization_mapping: dict[str, NormalizationMode] = field(default_factory=_default_normalization)

    # Network.
    rnn_type: str = "lstm"
    rnn_num_layers: int = 2
    rnn_hidden_size: int = 2048
    num_mixture_components: int = 10
    num_action_bins: int = 256
    log_scale_min: float = -7.0
    input_clip: float = 10.0

    # Training windows.
    window_min_length: int = 32
    window_max_length: int = 64
    drop_n_last_frames: int = 0

    # Acting.
    action_selection: str = "sample"
    temperature: float = 1.0

    # Precision (read by lerobot-train to configure Accelerate).
    dtype: str = "float32"

    # Optimizer preset (lerobot-train uses it unless --use_policy_training_preset=false).
    optimizer_lr: float = 2e-4
    optimizer_betas: tuple[float, float] = (0.9, 0.999)
    optimizer_weight_decay: float = 0.0
    optimizer_grad_clip_norm: float = 10.0

    def __post_init__(self) -> None:
        super().__post_init__()
        self._check_choice("rnn_type", self.rnn_type, RNN_TYPES)
        self._check_choice("action_selection", self.action_selection, SELECTION_MODES)
        self._check_choice("dtype", self.dtype, DTYPES)
        for name in ("rnn_num_layers", "rnn_hidden_size", "num_mixture_components", "window_min_length"):
            if getattr(self, name) < 1:
                raise ValueError(f"PlayBCConfig.{name} must be >= 1, got {getattr(self, name)}")
        if self.num_action_bins < 2:
            raise ValueError(f"PlayBCConfig.num_action_bins must be >= 2, got {self.num_action_bins}")
        if self.window_max_length < self.window_min_length:
            raise ValueError(
                f"PlayBCConfig.window_max_length ({self.window_max_length}) must be >= window_min_length "
                f"({self.window_min_length})"
            )
        for name in ("temperature", "optimizer_lr", "input_clip"):
            if not getattr(self, name) > 0:
                raise ValueError(f"PlayBCConfig.{name} must be > 0, got {getattr(self, name)}")
        if self.drop_n_last_frames < 0:
            raise ValueError(f"PlayBCConfig.drop_n_last_frames must be >= 0, got {self.drop_n_last_frames}")
        action_mode = self.normalization_mapping.get("ACTION")
        if action_mode is not NormalizationMode.MIN_MAX:
            raise ValueError(
                f"PlayBCConfig.normalization_mapping['ACTION'] must be MIN_MAX (the action bins span the "
                f"dataset's [min, max]), got {action_mode}"
            )

    @staticmethod
    def _check_choice(name: str, value: str, choices: tuple[str, ...]) -> None:
        if value not in choices:
            raise ValueError(f"PlayBCConfig.{name} must be one of {choices}, got {value!r}")

    # Dataset contract: single frames. Windows are cut from RAM by the policy (see policies/common/windows.py).
    @property
    def observation_delta_indices(self) -> None:
        return None

    @property
    def action_delta_indices(self) -> None:
        return None

    @property
    def reward_delta_indices(self) -> None:
        return None

    def get_optimizer_preset(self) -> AdamConfig:
        return AdamConfig(
            lr=self.optimizer_lr,
            betas=self.optimizer_betas,
            weight_decay=self.optimizer_weight_decay,
            grad_clip_norm=self.optimizer_grad_clip_norm,
        )

    def get_scheduler_preset(self) -> None:
        """Constant learning rate, as in the paper and LfP."""
        return None

    @property
    def state_keys(self) -> tuple[str, str]:
        """The two state inputs, concatenated in this order into the 19-D network input."""
        return (OBS_STATE, OBS_ENV_STATE)

    def validate_features(self) -> None:
        """Check that the robot state, the environment state and the action are among the features.

        Raises:
            ValueError: naming the missing or mistyped feature.
        """
        expected = {OBS_STATE: FeatureType.STATE, OBS_ENV_STATE: FeatureType.ENV}
        for key, ftype in expected.items():
            feature = self.input_features.get(key)
            if feature is None:
                raise ValueError(
                    f"Play-BC needs input feature {key!r} ({ftype.value}); the dataset/env provides "
                    f"{sorted(self.input_features)}"
                )
            if len(feature.shape) != 1:
                raise ValueError(f"input feature {key!r} must be a vector, got shape {tuple(feature.shape)}")
        action = self.output_features.get(ACTION)
        if action is None or len(action.shape) != 1:
            got = None if action is None else tuple(action.shape)
            raise ValueError(f"Play-BC needs a vector output feature {ACTION!r}; got {got}")

    @property
    def state_dims(self) -> dict[str, int]:
        """Width of each state input, from the input features."""
        return {key: int(self.input_features[key].shape[0]) for key in self.state_keys}

    @property
    def action_dim(self) -> int:
        """Width of the action, from the output features."""
        return int(self.output_features[ACTION].shape[0])
