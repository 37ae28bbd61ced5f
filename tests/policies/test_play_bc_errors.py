"""Bad input fails at start with a message naming the field or feature, the value and what was expected."""

import pytest
import torch
from lerobot.configs import NormalizationMode, PreTrainedConfig
from lerobot.policies.factory import make_policy
from play_datasets import write_play_dataset

from lerobot_play.datasets.features import OBS_ENV_STATE, OBS_STATE, dataset_features
from lerobot_play.policies.play_bc import PlayBCConfig
from lerobot_play.policies.play_bc.modeling_play_bc import PlayBCPolicy


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (
            {"rnn_type": "transformer"},
            r"PlayBCConfig.rnn_type must be one of \('lstm', 'gru'\), got 'transformer'",
        ),
        ({"action_selection": "best"}, r"action_selection must be one of .*got 'best'"),
        (
            {"window_min_length": 40, "window_max_length": 32},
            r"window_max_length \(32\) must be >= window_min",
        ),
        ({"temperature": 0.0}, r"PlayBCConfig.temperature must be > 0, got 0.0"),
        ({"decoder_hidden_size": 0}, r"PlayBCConfig.decoder_hidden_size must be >= 1, got 0"),
        (
            {
                "normalization_mapping": {
                    "STATE": NormalizationMode.MEAN_STD,
                    "ACTION": NormalizationMode.MEAN_STD,
                }
            },
            r"normalization_mapping\['ACTION'\] must be MIN_MAX",
        ),
    ],
)
def test_config_validation_names_field_and_value(overrides, message):
    with pytest.raises(ValueError, match=message):
        PlayBCConfig(**overrides)


def test_dataset_without_environment_state_is_refused(tmp_path):
    features = {k: v for k, v in dataset_features().items() if k != OBS_ENV_STATE}
    from lerobot.datasets import LeRobotDataset

    ds = LeRobotDataset("local/x", root=write_play_dataset(tmp_path / "ds", (10,), features=features))
    with pytest.raises(ValueError, match=r"needs input feature 'observation.environment_state'"):
        make_policy(PlayBCConfig(device="cpu", decoder_hidden_size=8), ds_meta=ds.meta)


def test_dataset_with_other_widths_than_the_checkpoint_is_refused(tmp_path, play_dataset):
    """Fine-tuning a checkpoint (8 + 11 state) on data with a 12-D environment state: clear error at start."""
    cfg = PlayBCConfig(device="cpu", decoder_hidden_size=8, num_mixture_components=2, push_to_hub=False)
    make_policy(cfg, ds_meta=play_dataset.meta).save_pretrained(tmp_path / "ckpt")

    features = dataset_features()
    features[OBS_ENV_STATE] = {
        **features[OBS_ENV_STATE],
        "shape": (12,),
        "names": [f"e{i}" for i in range(12)],
    }
    wide = write_play_dataset(tmp_path / "wide", (10,), features=features)
    from lerobot.datasets import LeRobotDataset

    meta = LeRobotDataset("local/wide", root=wide).meta
    loaded = PreTrainedConfig.from_pretrained(tmp_path / "ckpt")
    loaded.pretrained_path = tmp_path / "ckpt"
    with pytest.raises(
        ValueError, match=r"'observation.environment_state' has shape \(12,\); .* expects \(11,\)"
    ):
        make_policy(loaded, ds_meta=meta)
    # and a config built for other widths cannot load the checkpoint's tensors
    other = PlayBCConfig(device="cpu", decoder_hidden_size=8, num_mixture_components=2)
    other.input_features = {**loaded.input_features}
    other.input_features[OBS_STATE] = type(loaded.input_features[OBS_STATE])(
        type=loaded.input_features[OBS_STATE].type, shape=(9,)
    )
    other.output_features = loaded.output_features
    with pytest.raises(
        ValueError, match=r"tensor 'model.core.rnn.weight_ih_l0' has shape \(32, 19\).*\(32, 20\)"
    ):
        PlayBCPolicy.from_pretrained(tmp_path / "ckpt", config=other)


def test_acting_on_observations_of_the_wrong_width_names_the_key(play_dataset):
    policy = make_policy(PlayBCConfig(device="cpu", decoder_hidden_size=8), ds_meta=play_dataset.meta)
    with pytest.raises(
        ValueError, match=r"'observation.environment_state' has shape \(2, 10\); expected \(B, 11\)"
    ):
        policy.select_action({OBS_STATE: torch.zeros(2, 8), OBS_ENV_STATE: torch.zeros(2, 10)})
    with pytest.raises(KeyError, match="needs 'observation.environment_state'"):
        policy.select_action({OBS_STATE: torch.zeros(2, 8)})
    policy.select_action({OBS_STATE: torch.zeros(2, 8), OBS_ENV_STATE: torch.zeros(2, 11)})
    with pytest.raises(ValueError, match="batch size changed from 2 to 3 envs without a reset"):
        policy.select_action({OBS_STATE: torch.zeros(3, 8), OBS_ENV_STATE: torch.zeros(3, 11)})


def test_frame_batch_without_a_table_is_refused(play_dataset):
    policy = PlayBCPolicy(
        make_policy(PlayBCConfig(device="cpu", decoder_hidden_size=8), ds_meta=play_dataset.meta).config
    )
    frame = {OBS_STATE: torch.zeros(2, 8), OBS_ENV_STATE: torch.zeros(2, 11), "action": torch.zeros(2, 8)}
    with pytest.raises(RuntimeError, match="holds no window table"):
        policy(frame)
