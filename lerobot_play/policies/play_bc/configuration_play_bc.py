"""Configuration of Play-BC, the unconditional play policy pi(a_t | s_t) of Dinyari, Sermanet & Lynch.

Registered with LeRobot as policy type ``play_bc`` (``lerobot-train --policy.type=play_bc``). Every field
is a ``--policy.<field>=...`` flag. Paper defaults: a 2 x 2048 LSTM over the 19-D state, a mixture of
discretized logistics over 256 bins per action dimension, windows of 32-64 steps, Adam at lr 2e-4.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field, fields
from typing import Any

import draccus
from draccus.parsers.encoding import encode_choice
from lerobot.configs import NormalizationMode, PreTrainedConfig

from lerobot_play.config_checks import config_check
from lerobot_play.policies.common.discretized_logistic import SELECTION_MODES
from lerobot_play.policies.common.play_config import PlayPolicyConfig, default_normalization
from lerobot_play.policies.common.recurrent import RNN_TYPES

logger = logging.getLogger(__name__)

# Old field name -> new name. Play-BC's decoder knobs carry the names LMP and GCBC use
# (decoder_num_layers, decoder_hidden_size); configs and checkpoints with the old names still load.
RENAMED_FIELDS = {"rnn_num_layers": "decoder_num_layers", "rnn_hidden_size": "decoder_hidden_size"}


@PreTrainedConfig.register_subclass("play_bc")
@dataclass
class PlayBCConfig(PlayPolicyConfig):
    """Play-BC: a recurrent policy over the full state with a discretized-logistic mixture head.

    Args:
        normalization_mapping: normalization per feature type. ``ACTION`` must stay ``MIN_MAX``: it maps
            each action dimension's dataset ``[min, max]`` onto the head's bin range ``[-1, 1]``.
        rnn_type: recurrent cell of the action decoder, ``"lstm"`` (paper) or ``"gru"``.
        decoder_num_layers: stacked recurrent layers of the action decoder (paper: 2).
        decoder_hidden_size: units per recurrent layer (paper: 2048; 256 is the CPU size).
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
        drop_n_last_frames: frames at the end of every episode that never start a window (0: windows start
            at every frame, as in the paper).
        optimizer_lr: Adam learning rate (paper / LfP: 2e-4).
        optimizer_betas: Adam betas.
        optimizer_weight_decay: Adam weight decay.
        optimizer_grad_clip_norm: gradient-norm clip applied by ``lerobot-train``.
        rnn_num_layers: old name of ``decoder_num_layers``, read from configs and checkpoints that still
            use it (with a warning) and never written; None: not given.
        rnn_hidden_size: old name of ``decoder_hidden_size``, likewise.
    """

    # Inputs / outputs.
    n_obs_steps: int = 1
    normalization_mapping: dict[str, NormalizationMode] = field(default_factory=default_normalization)

    # Network: the recurrent action decoder (the names LMP and GCBC give theirs) and its head.
    rnn_type: str = "lstm"
    decoder_num_layers: int = 2
    decoder_hidden_size: int = 2048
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

    # Optimizer preset (lerobot-train uses it unless --use_policy_training_preset=false).
    optimizer_lr: float = 2e-4
    optimizer_betas: tuple[float, float] = (0.9, 0.999)
    optimizer_weight_decay: float = 0.0
    optimizer_grad_clip_norm: float = 10.0

    # Old names (see RENAMED_FIELDS): read, mapped onto the new ones, never saved.
    rnn_num_layers: int | None = None
    rnn_hidden_size: int | None = None

    @config_check
    def __post_init__(self) -> None:
        self._take_renamed_fields()
        super().__post_init__()
        self._check_choice("rnn_type", self.rnn_type, RNN_TYPES)
        self._check_choice("action_selection", self.action_selection, SELECTION_MODES)
        self._check_input_skip()
        for name in (
            "decoder_num_layers",
            "decoder_hidden_size",
            "num_mixture_components",
            "window_min_length",
        ):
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

    def _take_renamed_fields(self) -> None:
        """Move values given under an old name (in a config.json, a train_config.json or a
        ``--policy.<old>=`` flag) onto the new names, with one warning line."""
        taken = []
        for old, new in RENAMED_FIELDS.items():
            value = getattr(self, old)
            if value is None:
                continue
            current = getattr(self, new)
            if current not in (value, _DEFAULTS[new]):
                raise ValueError(
                    f"PlayBCConfig.{old}={value!r} and {new}={current!r}: {old} is the old name of {new}; "
                    f"give {new} only"
                )
            setattr(self, new, value)
            setattr(self, old, None)
            taken.append(f"{old}={value!r} as {new}")
        if taken:
            logger.warning(
                "PlayBCConfig: read the old field names %s (saved configs use the new names)",
                ", ".join(taken),
            )


_DEFAULTS = {f.name: f.default for f in fields(PlayBCConfig)}


@draccus.encode.register(PlayBCConfig)
def encode_play_bc_config(config: PlayBCConfig, declared_type: type | None = None) -> dict[str, Any]:
    """Encode as draccus does (the ``type`` key, then every field), less the old names: a saved config.json
    or train_config.json names only ``decoder_num_layers`` / ``decoder_hidden_size``."""
    encoded = encode_choice(config, PreTrainedConfig)
    for old in RENAMED_FIELDS:
        encoded.pop(old, None)
    return encoded
