"""Play-BC's decoder fields carry LMP's and GCBC's names; configs and checkpoints with the old names load."""

import json
import logging
from pathlib import Path

import draccus
import pytest
import torch
from lerobot.configs import PreTrainedConfig
from lerobot.policies.factory import make_policy, make_pre_post_processors

from lerobot_play.datasets.features import OBS_ENV_STATE, OBS_STATE
from lerobot_play.policies.play_bc import PlayBCConfig
from lerobot_play.policies.play_bc.configuration_play_bc import RENAMED_FIELDS
from lerobot_play.policies.play_bc.modeling_play_bc import PlayBCPolicy

NEW = {"decoder_num_layers": 2, "decoder_hidden_size": 24}
OLD = {"rnn_num_layers": 2, "rnn_hidden_size": 24}
WARNING = (
    "PlayBCConfig: read the old field names rnn_num_layers=2 as decoder_num_layers, rnn_hidden_size=24 as "
    "decoder_hidden_size (saved configs use the new names)"
)
LOGGER = "lerobot_play.policies.play_bc.configuration_play_bc"


def _config(**sizes) -> PlayBCConfig:
    return PlayBCConfig(device="cpu", push_to_hub=False, num_mixture_components=3, input_skip_size=8, **sizes)


def _to_old_names(config: dict) -> dict:
    """A config dict as it was saved under the old names (same order, same values)."""
    old = {new: old for old, new in RENAMED_FIELDS.items()}
    return {old.get(key, key): value for key, value in config.items()}


def _saved_fields(config: dict) -> dict:
    """A config's saved fields, less where it was loaded from and the run-time code-execution consent."""
    return {k: v for k, v in config.items() if k not in ("pretrained_path", "trust_remote_code")}


def _step(play_dataset, config: PlayBCConfig) -> tuple[PlayBCPolicy, float]:
    """One fixed-seed Adam step on one batch, as lerobot-train builds the policy."""
    torch.manual_seed(0)
    policy = make_policy(config, ds_meta=play_dataset.meta)
    pre, _ = make_pre_post_processors(config, dataset_stats=play_dataset.meta.stats)
    batch = pre(torch.utils.data.default_collate([play_dataset[i] for i in (3, 20, 50, 120)]))
    optimizer = torch.optim.Adam(policy.parameters(), lr=1e-3)
    torch.manual_seed(1)
    loss, _ = policy(batch)
    optimizer.zero_grad()
    loss.backward()
    optimizer.step()
    return policy, loss.item()


def _saved(policy: PlayBCPolicy, play_dataset, folder):
    pre, post = make_pre_post_processors(policy.config, dataset_stats=play_dataset.meta.stats)
    for part in (policy, pre, post):
        part.save_pretrained(folder)
    return folder


def _actions(policy: PlayBCPolicy, play_dataset) -> torch.Tensor:
    policy.eval()
    policy.reset()
    torch.manual_seed(3)
    rows = [play_dataset[i] for i in range(6)]
    return torch.stack(
        [policy.select_action({k: r[k][None] for k in (OBS_STATE, OBS_ENV_STATE)}) for r in rows]
    )


def test_old_names_compute_the_same_training_step(play_dataset, caplog):
    """Same seed, old or new names: same initial weights, same loss, same weights after the step."""
    new_policy, new_loss = _step(play_dataset, _config(**NEW))
    with caplog.at_level(logging.WARNING, logger=LOGGER):
        old_policy, old_loss = _step(play_dataset, _config(**OLD))
    assert [r.getMessage() for r in caplog.records if r.name == LOGGER] == [WARNING]
    assert old_policy.config.decoder_num_layers == 2 and old_policy.config.decoder_hidden_size == 24
    assert old_policy.config.rnn_num_layers is None and old_policy.config.rnn_hidden_size is None
    assert old_loss == new_loss
    new_state, old_state = new_policy.state_dict(), old_policy.state_dict()
    assert new_state.keys() == old_state.keys()
    assert all(torch.equal(new_state[k], old_state[k]) for k in new_state)


def test_new_names_round_trip_and_old_names_are_never_written(play_dataset, tmp_path, caplog):
    policy, _ = _step(play_dataset, _config(**NEW))
    folder = _saved(policy, play_dataset, tmp_path / "new")
    saved = json.loads((folder / "config.json").read_text())
    assert {k: saved[k] for k in NEW} == NEW
    assert not set(RENAMED_FIELDS) & set(saved)
    with caplog.at_level(logging.WARNING, logger=LOGGER):
        loaded = PlayBCPolicy.from_pretrained(folder)
    assert not [r for r in caplog.records if r.name == LOGGER]
    assert _saved_fields(draccus.encode(loaded.config)) == _saved_fields(draccus.encode(policy.config))


def test_a_checkpoint_with_the_old_names_loads_with_the_same_weights_and_actions(
    play_dataset, tmp_path, caplog
):
    policy, _ = _step(play_dataset, _config(**NEW))
    new = _saved(policy, play_dataset, tmp_path / "new")
    old = _saved(policy, play_dataset, tmp_path / "old")
    old_json = _to_old_names(json.loads((old / "config.json").read_text()))
    assert {k: old_json[k] for k in OLD} == OLD and not set(NEW) & set(old_json)
    (old / "config.json").write_text(json.dumps(old_json, indent=4))

    with caplog.at_level(logging.WARNING, logger=LOGGER):
        from_old = PlayBCPolicy.from_pretrained(old)
    assert [r.getMessage() for r in caplog.records if r.name == LOGGER] == [WARNING]
    from_new = PlayBCPolicy.from_pretrained(new)
    old_state, new_state = from_old.state_dict(), from_new.state_dict()
    assert old_state.keys() == new_state.keys()
    assert all(torch.equal(old_state[k], new_state[k]) for k in new_state)
    torch.testing.assert_close(
        _actions(from_old, play_dataset), _actions(from_new, play_dataset), rtol=0, atol=0
    )

    # the --policy.path route of lerobot-train / lerobot-eval: the config with the CLI's overrides
    config = PreTrainedConfig.from_pretrained(old, cli_overrides=["--device=cpu", "--temperature=0.5"])
    assert isinstance(config, PlayBCConfig) and config.temperature == 0.5
    assert (config.decoder_num_layers, config.decoder_hidden_size) == (2, 24)

    # saving what was loaded writes the new names: the same config.json as the new-name checkpoint
    from_old.save_pretrained(tmp_path / "resaved")
    resaved = json.loads((tmp_path / "resaved" / "config.json").read_text())
    assert _saved_fields(resaved) == _saved_fields(json.loads((new / "config.json").read_text()))


def test_a_train_config_with_the_old_names_loads(tmp_path, caplog):
    """The ``--config_path=.../train_config.json --resume=true`` route: the policy inside TrainPipelineConfig."""
    from lerobot.configs.default import DatasetConfig
    from lerobot.configs.train import TrainPipelineConfig

    train = TrainPipelineConfig(dataset=DatasetConfig(repo_id="local/policy_test"), policy=_config(**NEW))
    train._save_pretrained(tmp_path)
    path = tmp_path / "train_config.json"
    saved = json.loads(path.read_text())
    assert not set(RENAMED_FIELDS) & set(saved["policy"])
    path.write_text(json.dumps({**saved, "policy": _to_old_names(saved["policy"])}, indent=4))

    with caplog.at_level(logging.WARNING, logger=LOGGER):
        loaded = TrainPipelineConfig.from_pretrained(path)
    assert [r.getMessage() for r in caplog.records if r.name == LOGGER] == [WARNING]
    assert isinstance(loaded.policy, PlayBCConfig)
    assert _saved_fields(draccus.encode(loaded)["policy"]) == _saved_fields(saved["policy"])


def test_an_old_name_next_to_a_different_new_value_is_an_error():
    with pytest.raises(ValueError) as err:
        _config(rnn_hidden_size=24, decoder_hidden_size=32)
    assert str(err.value) == (
        "PlayBCConfig.rnn_hidden_size=24 and decoder_hidden_size=32: rnn_hidden_size is the old name of "
        "decoder_hidden_size; give decoder_hidden_size only"
    )
    same = _config(rnn_hidden_size=24, decoder_hidden_size=24)
    assert same.decoder_hidden_size == 24 and same.rnn_hidden_size is None


CONFIGS = Path(__file__).resolve().parents[2] / "configs"


@pytest.mark.parametrize(("name", "hidden"), [("train_play_bc_cpu", 256), ("train_play_bc_paper", 2048)])
def test_config_files_use_the_new_names(name, hidden, caplog):
    """The lerobot-train override files parse as stock lerobot-train parses --config_path, without the warning."""
    from lerobot.configs.train import TrainPipelineConfig

    path = CONFIGS / f"{name}.json"
    assert not set(RENAMED_FIELDS) & set(json.loads(path.read_text())["policy"])
    with caplog.at_level(logging.WARNING, logger=LOGGER):
        cfg = draccus.parse(TrainPipelineConfig, config_path=str(path), args=["--dataset.repo_id=local/x"])
    assert not [r for r in caplog.records if r.name == LOGGER]
    assert (cfg.policy.type, cfg.policy.decoder_num_layers, cfg.policy.decoder_hidden_size) == (
        "play_bc",
        2,
        hidden,
    )


def test_pipeline_configs_use_the_new_names():
    for path in sorted((CONFIGS / "pipeline").glob("*.json")):
        assert not any(old in path.read_text() for old in RENAMED_FIELDS), path.name
