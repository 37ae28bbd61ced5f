"""Hindsight goals (last real step), goal spaces, eval-time goal normalization and source selection."""

import pytest
import torch

from lerobot_play.cli import main
from lerobot_play.datasets.features import OBS_ENV_STATE, OBS_GOAL, OBS_STATE
from lerobot_play.datasets.sources import episodes_with_sources
from lerobot_play.policies.common.goals import last_real_step, select_goal_dims
from lerobot_play.policies.common.state_encoding import (
    ENCODED_DIM,
    ENV_FEATURES,
    POSITION_ORIGIN,
    POSITION_SCALE,
    encode_state,
)


def test_last_real_step_ignores_padding():
    window = torch.arange(2 * 4 * 3, dtype=torch.float32).view(2, 4, 3)
    is_pad = torch.tensor([[False, False, True, True], [False, False, False, False]])
    window[0, 2:] = -1e6  # garbage in padded slots
    torch.testing.assert_close(last_real_step(window, is_pad), torch.stack([window[0, 1], window[1, 3]]))
    with pytest.raises(ValueError, match="suffix"):
        last_real_step(window, torch.tensor([[True, False, False, False]] * 2))
    with pytest.raises(ValueError, match="at least one real"):
        last_real_step(window, torch.ones(2, 4, dtype=torch.bool))


def _frame_and_episode_columns(meta, encoding: str = "continuous"):
    """Frame index from a network input's first feature (state[0] = frame index in the test dataset): the
    encoded end-effector x (decimetres from the origin), or the normalized state[0] (``"raw"``)."""
    if encoding == "continuous":
        return lambda v: round(v * POSITION_SCALE + POSITION_ORIGIN[0])
    mean_s, std_s = float(meta.stats[OBS_STATE]["mean"][0]), float(meta.stats[OBS_STATE]["std"][0])
    return lambda v: round(v * (std_s + 1e-8) + mean_s)


@pytest.mark.parametrize("policy_type", ["lmp", "gcbc"])
def test_table_goal_is_the_last_real_state_of_the_window(tiny_policy, goal_dataset_meta, policy_type):
    """Windows starting near an episode end are cut there: the goal is that episode's last frame."""
    policy = tiny_policy(policy_type)
    ends = torch.tensor(list(goal_dataset_meta.episodes["dataset_to_index"]))  # (E,) one past each last frame
    starts = torch.tensor([0, 25, 29, 31, 79, 85, 99, 150, 159])  # late starts of episodes 0, 1, 2, 3
    frames = policy.window_source.table.frames(starts)
    batch = {"index": starts, **frames}
    torch.manual_seed(0)
    windows = policy.window_source.windows(batch)
    denorm = _frame_and_episode_columns(goal_dataset_meta)
    goal_frames = [denorm(v) for v in windows.goal[:, 0].tolist()]
    for start, length, goal_frame in zip(starts.tolist(), windows.lengths.tolist(), goal_frames, strict=True):
        end = int(ends[ends > start][0])
        assert 1 <= length <= min(16, end - start)
        assert goal_frame == start + length - 1  # last real step, never a padded slot
        assert goal_frame < end  # never a frame of the next episode
    assert windows.lengths.min() < 8  # some windows were cut by their episode's end
    torch.testing.assert_close(
        windows.goal, torch.stack([windows.states[b, n - 1] for b, n in enumerate(windows.lengths)])
    )


@pytest.mark.parametrize("encoding", ["continuous", "raw"])
def test_env_goal_space_keeps_the_environment_dims(tiny_policy, encoding):
    policy = tiny_policy("gcbc", goal_space="env", state_encoding=encoding)
    assert policy.config.goal_dim == (ENCODED_DIM - ENV_FEATURES.start if encoding == "continuous" else 11)
    state = torch.arange(19.0).view(1, 19)
    torch.testing.assert_close(select_goal_dims(state, "env"), state[:, 8:])
    batch = {
        "observation.state": torch.randn(2, 6, 8),
        "observation.environment_state": torch.randn(2, 6, 11),
        "action": torch.zeros(2, 6, 8),
    }
    windows = policy._training_windows(batch)
    last = torch.cat([batch["observation.state"][:, -1], batch["observation.environment_state"][:, -1]], -1)
    expected = encode_state(last)[:, ENV_FEATURES] if encoding == "continuous" else last[:, 8:]
    torch.testing.assert_close(windows.goal, expected)


def test_continuous_encoding_needs_raw_states():
    from lerobot.configs import NormalizationMode

    from lerobot_play.policies.gcbc.configuration_gcbc import GCBCConfig

    assert GCBCConfig().normalization_mapping["STATE"] is NormalizationMode.IDENTITY
    assert GCBCConfig(state_encoding="raw").normalization_mapping["ENV"] is NormalizationMode.MEAN_STD
    bad = {
        "STATE": NormalizationMode.MEAN_STD,
        "ENV": NormalizationMode.IDENTITY,
        "ACTION": NormalizationMode.MIN_MAX,
    }
    with pytest.raises(ValueError, match=r"normalization_mapping\['STATE'\] must be IDENTITY"):
        GCBCConfig(normalization_mapping=bad)
    with pytest.raises(ValueError, match="state_encoding must be one of"):
        GCBCConfig(state_encoding="sincos")


def test_goal_is_normalized_with_the_stats_of_the_state_it_mirrors(tiny_policy, goal_dataset_meta):
    from lerobot.policies.factory import make_pre_post_processors

    policy = tiny_policy("lmp", state_encoding="raw")
    pre, _ = make_pre_post_processors(policy.config, dataset_stats=goal_dataset_meta.stats)
    g = torch.Generator().manual_seed(0)
    obs = {
        OBS_STATE: torch.randn(3, 8, generator=g),
        OBS_ENV_STATE: torch.randn(3, 11, generator=g),
        OBS_GOAL: torch.randn(3, 19, generator=g) * 5,
    }
    out = pre(dict(obs))
    without_goal = pre({k: v for k, v in obs.items() if k != OBS_GOAL})
    stats = goal_dataset_meta.stats
    mean = torch.cat([torch.as_tensor(stats[k]["mean"]) for k in (OBS_STATE, OBS_ENV_STATE)]).float()
    std = torch.cat([torch.as_tensor(stats[k]["std"]) for k in (OBS_STATE, OBS_ENV_STATE)]).float()
    torch.testing.assert_close(out[OBS_GOAL], (obs[OBS_GOAL] - mean) / (std + 1e-8))
    for key in (OBS_STATE, OBS_ENV_STATE):
        torch.testing.assert_close(out[key], without_goal[key])
    assert "observation.goal_packed" not in out
    with pytest.raises(ValueError, match="19-D"):
        pre({**obs, OBS_GOAL: torch.zeros(3, 11)})


def test_continuous_encoding_goal_passes_the_preprocessor_raw(tiny_policy, goal_dataset_meta):
    from lerobot.policies.factory import make_pre_post_processors

    policy = tiny_policy("lmp")
    pre, _ = make_pre_post_processors(policy.config, dataset_stats=goal_dataset_meta.stats)
    g = torch.Generator().manual_seed(0)
    obs = {
        OBS_STATE: torch.randn(3, 8, generator=g),
        OBS_ENV_STATE: torch.randn(3, 11, generator=g),
        OBS_GOAL: torch.randn(3, 19, generator=g),
    }
    out = pre(dict(obs))
    for key in (OBS_STATE, OBS_ENV_STATE, OBS_GOAL):
        torch.testing.assert_close(out[key], obs[key])


def test_episodes_with_sources(goal_dataset_root):
    assert episodes_with_sources(goal_dataset_root, ["human"]) == [0, 3]
    assert episodes_with_sources(goal_dataset_root, ["human", "cloned"]) == [0, 1, 3]
    assert episodes_with_sources(goal_dataset_root, ["random"]) == [2]
    with pytest.raises(ValueError, match="subset of"):
        episodes_with_sources(goal_dataset_root, ["humans"])


def test_episodes_command_prints_the_list_lerobot_train_reads(goal_dataset_root, capsys, tmp_path):
    main(["episodes", f"--root={goal_dataset_root}", "--sources=human,cloned"])
    assert capsys.readouterr().out.strip() == "[0, 1, 3]"
    with pytest.raises(SystemExit) as stop:
        main(["episodes", f"--root={goal_dataset_root}", "--sources=humans"])
    assert str(stop.value.code).startswith("lerobot-play episodes: sources must be a non-empty subset of")
    with pytest.raises(SystemExit) as stop:
        main(["episodes", f"--root={tmp_path}"])
    assert str(stop.value.code) == (
        f"lerobot-play episodes: {tmp_path}: no data/*/*.parquet files; expected a local LeRobotDataset v3 root"
    )
