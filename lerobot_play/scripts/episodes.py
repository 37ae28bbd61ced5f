"""``lerobot-play episodes --root=DATA --sources=human,cloned``: the episodes of a play dataset whose frames
come from the given sources, as the JSON list that stock ``lerobot-train --dataset.episodes=`` reads::

    EPISODES=$(lerobot-play episodes --root=DATA --sources=human,cloned)
    lerobot-train --policy.type=lmp --dataset.root=DATA --dataset.episodes="$EPISODES" ...

It prints a list such as ``[0, 1, 4]``, which draccus parses as ``list[int]``.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass

from lerobot_play.datasets.features import SOURCES
from lerobot_play.datasets.sources import episodes_with_sources
from lerobot_play.scripts.flags import parse_flags


@dataclass
class EpisodesConfig:
    """Flags of ``lerobot-play episodes``.

    Args:
        root: a local LeRobotDataset v3 root (its ``data/`` parquet files are read).
        sources: comma-separated subset of the play sources (human, cloned, random).
    """

    root: str = ""
    sources: str = ",".join(SOURCES)


def main(argv: list[str]) -> None:
    """Print the selected episodes as a JSON list; bad flags and datasets end in one line."""
    cfg = parse_flags("episodes", EpisodesConfig, argv)
    if not cfg.root:
        sys.exit("lerobot-play episodes: --root: expected a local LeRobotDataset root")
    try:
        episodes = episodes_with_sources(cfg.root, cfg.sources.split(","))
    except ValueError as err:
        sys.exit(f"lerobot-play episodes: {err}")
    print(json.dumps(episodes))
