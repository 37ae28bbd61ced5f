"""The RAM frame table and its window gatherer, on a real LeRobotDataset."""

import numpy as np
import pytest
import torch
from play_datasets import EPISODE_LENGTHS

from lerobot_play.datasets.features import ACTION, ACTION_DIM, ENV_DIM, OBS_ENV_STATE, OBS_STATE, STATE_DIM
from lerobot_play.policies.common.windows import FrameTable

WIDTHS = {OBS_STATE: STATE_DIM, OBS_ENV_STATE: ENV_DIM, ACTION: ACTION_DIM}


@pytest.fixture(scope="module")
def table(play_dataset):
    return FrameTable.from_dataset_meta(play_dataset.meta, WIDTHS)


def test_table_holds_exactly_the_dataset_columns(table, play_dataset):
    assert table.num_frames == sum(EPISODE_LENGTHS)
    for i in (0, 4, 5, 44, 45, 204):
        item = play_dataset[i]
        for key in WIDTHS:
            assert torch.equal(table.columns[key][i], item[key]), (key, i)
    ends = np.cumsum(EPISODE_LENGTHS)
    expected_end = np.repeat(ends, EPISODE_LENGTHS)
    assert torch.equal(table.episode_end, torch.from_numpy(expected_end))


@pytest.mark.parametrize(("min_len", "max_len"), [(3, 12), (32, 64), (7, 7)])
def test_windows_stay_in_their_episode_and_mark_padding(table, min_len, max_len):
    start = torch.arange(table.num_frames)
    torch.manual_seed(0)
    win = table.windows(start, min_len, max_len)
    state, env = win.values[OBS_STATE], win.values[OBS_ENV_STATE]  # (B, T, 8), (B, T, 11)
    episode_of_start = env[:, 0, 0]
    available = table.episode_end - start
    assert (win.lengths >= 1).all() and (win.lengths <= max_len).all()
    assert ((win.lengths >= min_len) | (win.lengths == available)).all()  # short only where cut at an end
    assert (win.lengths <= available).all()
    steps = torch.arange(state.shape[1])
    assert torch.equal(win.is_pad, steps[None] >= win.lengths[:, None])
    real = ~win.is_pad
    assert (env[..., 0] == episode_of_start[:, None])[real].all()  # never crosses an episode boundary
    assert (state[..., 0] == (start[:, None] + steps[None]).float())[real].all()  # consecutive frames
    last = torch.arange(len(start)), win.lengths - 1
    for key, values in win.values.items():
        assert torch.equal(win.last[key], values[last])
        padded = values[win.is_pad]
        rows = torch.nonzero(win.is_pad)[:, 0]
        assert torch.equal(padded, win.last[key][rows])  # padding repeats the last real frame


def test_window_lengths_cover_the_configured_range(table):
    start = torch.full((2000,), 120)  # 5 frames into the 90-frame episode: 85 frames left
    torch.manual_seed(1)
    lengths = table.windows(start, 32, 64).lengths
    assert lengths.min().item() == 32 and lengths.max().item() == 64
    assert len(torch.unique(lengths)) == 33


def test_episode_subset_windows_stay_in_the_subset(play_dataset_root, table):
    """As lerobot-train samples with --dataset.episodes=[1,3]: EpisodeAwareSampler over a subset dataset."""
    from lerobot.datasets import EpisodeAwareSampler, LeRobotDataset

    subset = LeRobotDataset("local/policy_test", root=play_dataset_root, episodes=[1, 3])
    sampler = EpisodeAwareSampler(
        subset.meta.episodes["dataset_from_index"],
        subset.meta.episodes["dataset_to_index"],
        episode_indices_to_use=subset.episodes,
        shuffle=True,
        absolute_to_relative_idx=subset.absolute_to_relative_idx,
    )
    loader = torch.utils.data.DataLoader(subset, batch_size=len(sampler), sampler=sampler)
    batch = next(iter(loader))
    assert len(batch["index"]) == EPISODE_LENGTHS[1] + EPISODE_LENGTHS[3]
    win = table.windows(batch["index"], 32, 64)
    episodes = win.values[OBS_ENV_STATE][..., 0][~win.is_pad]
    assert set(episodes.long().tolist()) == {1, 3}
    assert torch.equal(win.values[OBS_STATE][:, 0, 0], batch["index"].float())


def test_bad_requests_name_the_problem(play_dataset, table):
    with pytest.raises(ValueError, match=r"no feature 'observation.goal'"):
        FrameTable.from_dataset_meta(play_dataset.meta, {"observation.goal": 19})
    with pytest.raises(ValueError, match=r"'observation.state' has shape \(8,\); expected \(9,\)"):
        FrameTable.from_dataset_meta(play_dataset.meta, {OBS_STATE: 9})
    with pytest.raises(IndexError, match="frame index out of range"):
        table.windows(torch.tensor([table.num_frames]), 3, 5)
    with pytest.raises(ValueError, match="min_length <= max_length"):
        table.windows(torch.tensor([0]), 6, 5)
