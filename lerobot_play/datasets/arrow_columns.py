"""Hand an episode's plain columns to ``datasets.Dataset.from_dict`` as Arrow arrays.

LeRobot's ``save_episode`` builds each episode's table with ``datasets.Dataset.from_dict(ep_dict,
features=...)``. Given numpy columns, ``from_dict`` turns them into Python lists and encodes every row of
every column in Python (``Features.encode_column``): about 45-80 ms per 1800-frame episode for a play
dataset's 11 columns, half of ``save_episode``'s time. Given Arrow arrays, it only casts them to the
feature types (``cast_array_to_feature``). The table, and so the parquet bytes, are the same; the test
``tests/datasets/test_writer_fast_path.py`` compares every written file with the stock path's.

Only numeric and string ``Value`` columns and fixed-length ``List`` columns of numbers are converted;
anything else (images, nested features, other shapes) goes through ``from_dict`` as before.
"""

from __future__ import annotations

import contextlib
import types
from collections.abc import Iterator

import datasets
import numpy as np
import pyarrow as pa
from datasets.fingerprint import generate_random_fingerprint


def to_arrow(column, feature) -> pa.Array | None:
    """``column`` (one value per frame) as an Arrow array, or None when it is not a plain column (then
    ``datasets`` encodes it, and reports bad values in its own words)."""
    try:
        return _plain_array(column, feature)
    except (pa.ArrowException, TypeError, ValueError):
        return None


def _plain_array(column, feature) -> pa.Array | None:
    if isinstance(feature, datasets.Value):
        values = np.asarray(column)
        if values.ndim != 1:
            return None
        if feature.dtype == "string":
            return pa.array(values.tolist(), type=pa.string()) if values.dtype.kind in "UO" else None
        if values.dtype.kind not in "biuf":
            return None
        return pa.array(values)
    if isinstance(feature, datasets.List) and isinstance(feature.feature, datasets.Value):
        values = np.asarray(column)
        if values.ndim != 2 or values.dtype.kind not in "biuf" or feature.length != values.shape[1]:
            return None
        return pa.FixedSizeListArray.from_arrays(pa.array(values.reshape(-1)), values.shape[1])
    return None


def _from_dict(mapping: dict, features=None, **kwargs) -> datasets.Dataset:
    """``datasets.Dataset.from_dict`` with every plain column of ``mapping`` passed as an Arrow array."""
    if features is not None:
        converted = {}
        for key, column in mapping.items():
            array = to_arrow(column, features[key]) if key in features else None
            converted[key] = column if array is None else array
        mapping = converted
    return _Unhashed.from_dict(mapping, features=features, **kwargs)


class _Unhashed(datasets.Dataset):
    """A ``datasets.Dataset`` that is not fingerprinted by hashing its table.

    ``Dataset.__init__`` without a fingerprint pickles the whole table to hash it (about a quarter of
    ``save_episode``'s time for a 1800-frame episode). LeRobot only writes the episode's table to parquet and
    drops the object; a fingerprint names a dataset for ``datasets``' cache, so a random one, as ``datasets``
    itself uses when hashing fails, is enough. The table and the parquet bytes are unchanged.
    """

    def __init__(self, arrow_table, info=None, split=None, indices_table=None, fingerprint=None):
        fingerprint = fingerprint if fingerprint is not None else generate_random_fingerprint()
        super().__init__(
            arrow_table, info=info, split=split, indices_table=indices_table, fingerprint=fingerprint
        )


class _DatasetsWithArrowColumns(types.ModuleType):
    """The ``datasets`` module as LeRobot's writer sees it: ``Dataset.from_dict`` is :func:`_from_dict`,
    every other name is the real module's."""

    Dataset = types.SimpleNamespace(from_dict=_from_dict)

    def __getattr__(self, name: str):
        return getattr(datasets, name)


@contextlib.contextmanager
def arrow_columns(module) -> Iterator[None]:
    """Within the scope, ``module.datasets`` (LeRobot's ``dataset_writer``) builds tables from Arrow columns.

    The caller serialises the scope (the swap is module-global); the module is restored after.
    """
    original = module.datasets
    module.datasets = _DatasetsWithArrowColumns("datasets")
    try:
        yield
    finally:
        module.datasets = original
