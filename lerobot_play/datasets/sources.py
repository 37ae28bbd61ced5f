"""Select training episodes by where they came from (the per-frame ``source`` column: human/cloned/random).

Stock ``lerobot-train`` selects episodes with ``--dataset.episodes=[...]``; :func:`episodes_with_sources`
computes that list from a local play dataset, and ``lerobot-play episodes`` prints it
(:mod:`lerobot_play.scripts.episodes`). The windows of the goal-conditioned policies never leave an
episode, so they stay inside the selection.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from lerobot_play.datasets.features import SOURCE_KEY, SOURCES

EPISODE_INDEX_KEY = "episode_index"


def episodes_with_sources(root: str | Path, sources: Iterable[str]) -> list[int]:
    """Sorted indices of the episodes of the dataset at ``root`` whose frames come from ``sources``.

    Args:
        root: a local LeRobotDataset v3 root (its ``data/`` parquet files are read, not the Hub).
        sources: any of :data:`~lerobot_play.datasets.features.SOURCES`.

    Raises:
        ValueError: naming the value, for an unknown source, a dataset without a ``source`` column,
            or an episode whose frames carry more than one source.
    """
    wanted = set(sources)
    unknown = wanted - set(SOURCES)
    if not wanted or unknown:
        raise ValueError(f"sources must be a non-empty subset of {SOURCES}, got {sorted(wanted)}")
    files = sorted((Path(root) / "data").glob("*/*.parquet"))
    if not files:
        raise ValueError(f"{root}: no data/*/*.parquet files; expected a local LeRobotDataset v3 root")
    tables = []
    for path in files:
        names = pq.read_schema(path).names
        if SOURCE_KEY not in names:
            raise ValueError(
                f"{path}: no {SOURCE_KEY!r} column; play datasets store the source of every frame"
            )
        tables.append(pq.read_table(path, columns=[EPISODE_INDEX_KEY, SOURCE_KEY]))
    table = pa.concat_tables(tables)
    episodes = table.column(EPISODE_INDEX_KEY).to_numpy()
    labels = np.asarray(table.column(SOURCE_KEY).to_pylist(), dtype=object)
    selected = []
    for episode in np.unique(episodes):
        found = set(labels[episodes == episode])
        if len(found) != 1:
            raise ValueError(f"{root}: episode {int(episode)} mixes sources {sorted(found)}")
        if found <= wanted:
            selected.append(int(episode))
    return selected
