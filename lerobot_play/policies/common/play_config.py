"""What every play policy config shares (Play-BC, LMP, GCBC); not a registered type.

All three read single frames from the dataset (their windows and goals are cut from RAM by the policy, see
``windows.py``), take the 19-D state as two inputs and an 8-D action, bin actions over the dataset's
``[min, max]`` and train with Adam at a constant learning rate. Subclasses declare the fields
(``optimizer_lr``, ``optimizer_betas``, ``optimizer_weight_decay``, ``optimizer_grad_clip_norm``) that the
presets read.
"""

from __future__ import annotations

from dataclasses import dataclass

from lerobot.configs import FeatureType, NormalizationMode, PreTrainedConfig
from lerobot.optim import AdamConfig

from lerobot_play.config_checks import config_check
from lerobot_play.datasets.features import ACTION, DERIVED_FEATURES
from lerobot_play.policies.common.goals import STATE_KEYS


def default_normalization() -> dict[str, NormalizationMode]:
    """Mean/std for both state inputs; ``MIN_MAX`` for the action, whose bins span its dataset [min, max]."""
    return {
        "STATE": NormalizationMode.MEAN_STD,
        "ENV": NormalizationMode.MEAN_STD,
        "ACTION": NormalizationMode.MIN_MAX,
    }


@dataclass
class PlayPolicyConfig(PreTrainedConfig):
    """Dataset contract, presets and feature checks of a recurrent play policy over the 19-D state.

    Args:
        state_delta_input: also feed the state change ``s_t - s_{t-1}`` (scaled to unit spread on the
            training set, zero at an episode's first frame) to the recurrent core and, through a skip
            connection, to the action head (:mod:`lerobot_play.policies.common.state_delta`). Off by default
            and in the paper's configs (the paper's networks read ``s_t`` only); on in the LMP and GCBC CPU
            configs, whose small decoders and short budgets never learnt to read the motion from ``s_t``
            alone (``docs/results/state_delta_input.md``).
        input_skip_size: width of a two-layer ReLU MLP of the decoder's step input whose output joins the
            recurrent features at the action head (:mod:`lerobot_play.policies.common.input_skip`); 0
            (default, the paper's decoder): off. On in the CPU configs, whose small LSTMs did not learn
            the actions' dependence on the current input (``docs/results/decoder_input_skip.md``).
    """

    state_delta_input: bool = False
    input_skip_size: int = 0

    def _check_input_skip(self) -> None:
        if not (isinstance(self.input_skip_size, int) and self.input_skip_size >= 0):
            raise ValueError(
                f"{type(self).__name__}.input_skip_size must be an integer >= 0 (0: off), "
                f"got {self.input_skip_size!r}"
            )

    def _check_choice(self, name: str, value: str, choices: tuple[str, ...]) -> None:
        if value not in choices:
            raise ValueError(f"{type(self).__name__}.{name} must be one of {choices}, got {value!r}")

    # Dataset contract: single frames; windows and goals are cut from RAM by the policy.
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
        return STATE_KEYS

    @config_check
    def validate_features(self) -> None:
        """Check that the robot state, the environment state and the action are among the features, and
        drop the dataset's :data:`~lerobot_play.datasets.features.DERIVED_FEATURES` (functions of the 19-D
        state, e.g. ``observation.block_rotation``) from the inputs: the networks read the two state inputs
        only, so the processors, the saved config and ``lerobot-eval``'s checkpoint check leave them out too,
        and a policy trained on a dataset written without them has the same inputs.

        Raises:
            ValueError: naming the missing or mistyped feature.
        """
        for key in DERIVED_FEATURES:
            (self.input_features or {}).pop(key, None)
        expected = dict(zip(self.state_keys, (FeatureType.STATE, FeatureType.ENV), strict=True))
        for key, ftype in expected.items():
            feature = self.input_features.get(key)
            if feature is None:
                raise ValueError(
                    f"{type(self).__name__} needs input feature {key!r} ({ftype.value}); the dataset/env "
                    f"provides {sorted(self.input_features)}"
                )
            if len(feature.shape) != 1:
                raise ValueError(f"input feature {key!r} must be a vector, got shape {tuple(feature.shape)}")
        action = self.output_features.get(ACTION)
        if action is None or len(action.shape) != 1:
            got = None if action is None else tuple(action.shape)
            raise ValueError(f"{type(self).__name__} needs a vector output feature {ACTION!r}; got {got}")

    @property
    def state_dims(self) -> dict[str, int]:
        """Width of each state input (robot, environment), from the input features."""
        return {key: int(self.input_features[key].shape[0]) for key in self.state_keys}

    @property
    def state_dim(self) -> int:
        """Width of the concatenated state input (19)."""
        return sum(self.state_dims.values())

    @property
    def state_delta_dim(self) -> int:
        """Width of the state-change input: the state's with ``state_delta_input``, else 0."""
        return self.state_dim if self.state_delta_input else 0

    @property
    def action_dim(self) -> int:
        """Width of the action, from the output features."""
        return int(self.output_features[ACTION].shape[0])
