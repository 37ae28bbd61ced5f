"""The random-exploration baseline: actions ~ Normal(mean, std of the human actions), clipped to their range.

Per step and dimension, ``a ~ Normal(mean_i, std_i)`` clipped to ``[min_i, max_i]`` of the human play
actions of ``--reference`` (its dataset stats; computed from its ``source == human`` frames when the
dataset also holds other sources), in one-minute episodes from the same start states as cloned play
(human frames of the reference by default). Frames carry ``source="random"``. The rollout machinery is
the same as for cloned play (:mod:`lerobot_play.rollout`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.rollout.actors import ActorSpec
from lerobot_play.rollout.config import RolloutConfig
from lerobot_play.rollout.runner import run

SOURCE = "random"
PRODUCER = "random_gaussian/v1"
STAT_NAMES = ("mean", "std", "min", "max")


@dataclass
class RandomPlayConfig(RolloutConfig):
    """Flags of ``lerobot-play random`` (plus every :class:`~lerobot_play.rollout.config.RolloutConfig` flag).

    Args:
        reference: the human play dataset whose action statistics define the distribution; also the
            default ``--initial_states``.
    """

    # Human play dataset: the action statistics, and the default --initial_states.
    reference: str = ""

    def __post_init__(self) -> None:
        if not self.reference or not (Path(self.reference) / "meta" / "info.json").is_file():
            raise ValueError(
                f"--reference={self.reference!r}: expected a human play dataset directory (meta/info.json)"
            )
        if not self.initial_states:
            self.initial_states = self.reference
        super().__post_init__()


def human_action_stats(reference: str | Path) -> dict[str, np.ndarray]:
    """Per-dimension ``mean``, ``std``, ``min``, ``max`` (8,) of the human actions of a dataset.

    Uses the dataset's own stats (``meta/stats.json``) when every frame is human, else recomputes them
    from the ``source == human`` frames.

    Raises:
        ValueError: if the dataset has no human frames.
    """
    from lerobot.datasets import LeRobotDatasetMetadata

    from lerobot_play.rollout.initial_states import read_columns

    meta = LeRobotDatasetMetadata("local/reference", root=reference)
    has_source = F.SOURCE_KEY in meta.features
    cols = read_columns(reference, (F.ACTION,) + ((F.SOURCE_KEY,) if has_source else ()))
    human = cols[F.SOURCE_KEY].astype(str) == "human" if has_source else np.ones(len(cols[F.ACTION]), bool)
    if not human.any():
        raise ValueError(f"--reference={reference}: no frames with source 'human'")
    if human.all():
        return {name: np.asarray(meta.stats[F.ACTION][name], dtype=np.float64) for name in STAT_NAMES}
    actions = cols[F.ACTION][human].astype(np.float64)
    return {"mean": actions.mean(0), "std": actions.std(0), "min": actions.min(0), "max": actions.max(0)}


def generate_random_play(cfg: RandomPlayConfig, make_env=None) -> dict:
    """Generate (or resume, or merge) a random-exploration run; returns the run summary."""
    stats = human_action_stats(cfg.reference)
    actor = ActorSpec(kind="random", action_stats={k: v.tolist() for k, v in stats.items()})
    return run(cfg.run_spec(actor, SOURCE, producer=PRODUCER, make_env=make_env))
