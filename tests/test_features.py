"""The one schema: dimensions, bounds and LeRobotDataset features agree with each other."""

import numpy as np
import pytest

from lerobot_play.datasets import features as F


def test_dimensions_are_the_papers():
    assert (F.STATE_DIM, F.ENV_DIM, F.ACTION_DIM, F.FULL_STATE_DIM) == (8, 11, 8, 19)
    assert len(set(F.FULL_STATE_NAMES)) == 19
    assert len(set(F.ACTION_NAMES)) == 8


@pytest.mark.parametrize("dims", [F.STATE_DIMS, F.ENV_DIMS, F.ACTION_DIMS], ids=["state", "env", "action"])
def test_bounds_are_ordered_and_float32(dims):
    low, high = F._box(dims)
    assert low.dtype == np.float32 and high.dtype == np.float32
    assert np.all(low < high)


def test_dataset_features_shapes_match_names():
    feats = F.dataset_features(camera_names=("front",), image_size=(64, 96))
    for key in (F.OBS_STATE, F.OBS_ENV_STATE, F.ACTION):
        assert feats[key]["shape"] == (len(feats[key]["names"]),)
    assert feats["observation.images.front"]["shape"] == (64, 96, 3)
    assert F.SOURCE_KEY in feats and not F.SOURCE_KEY.startswith(("observation", "action"))


def test_markdown_table_lists_every_dimension():
    table = F.markdown_table()
    assert table.count("\n") == 1 + F.STATE_DIM + F.ENV_DIM + F.BLOCK_ROTATION_DIM + F.ACTION_DIM
