"""State-space coverage of play data, the paper's measure: unique occupied cells of the quantised env state.

Each of the 11 environment dims (block pose, door, drawer, buttons) is quantised into ``NUM_BINS`` = 10
bins: ``INNER_BINS`` = 8 equal bins between the HUMAN data's min and max of that dim, plus one bin below
the min and one above the max. A frame is one cell of the 10^11 grid; coverage is the number of unique
cells occupied. :func:`coverage_curve` counts them cumulatively over hours of data, human first, then each
other source on top, and gives the new cells per hour of each source.

Pure numpy; :func:`load_env_states` reads the arrays from LeRobotDatasets through their Arrow table.

Command line (prints a JSON report)::

    python -m lerobot_play.coverage --human=data/human_play --other cloned=data/cloned/dataset \\
        --other random=data/random/dataset
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F

INNER_BINS = 8
"""Equal-width bins between the human min and max of a dim."""
NUM_BINS = INNER_BINS + 2
"""Bins per dim: one below the human min, the inner bins, one above the human max."""
FRAMES_PER_HOUR = 3600 * F.FPS
"""Frames in one hour of play at ``features.FPS``."""
CURVE_POINTS = 20
"""Points of the cumulative curve per source."""


@dataclass(frozen=True)
class Quantizer:
    """Bin edges per dim from reference data (the human play).

    Attributes:
        low: (D,) reference minimum per dim.
        high: (D,) reference maximum per dim.
    """

    low: np.ndarray
    high: np.ndarray

    @classmethod
    def from_reference(cls, env_states: np.ndarray) -> Quantizer:
        """Min and max per dim of the reference ``env_states`` (N, D).

        Raises:
            ValueError: for an empty or non-2-D array, or non-finite values.
        """
        x = _as_states(env_states, "reference env_states")
        if len(x) == 0:
            raise ValueError("reference env_states: expected at least one frame, got 0")
        return cls(low=x.min(axis=0), high=x.max(axis=0))

    def bins(self, env_states: np.ndarray) -> np.ndarray:
        """(N, D) int64 bin indices: 0 below ``low``, 1..8 the equal bins, 9 above ``high``.

        A dim with ``high == low`` has one inner bin (1) for that value.
        """
        x = _as_states(env_states, "env_states")
        if x.shape[1] != len(self.low):
            raise ValueError(f"env_states: expected {len(self.low)} dims (the reference's), got {x.shape[1]}")
        span = self.high - self.low
        width = np.where(span > 0, span / INNER_BINS, 1.0)
        inner = np.clip(np.floor((x - self.low) / width), 0, INNER_BINS - 1).astype(np.int64) + 1
        return np.where(x < self.low, 0, np.where(x > self.high, NUM_BINS - 1, inner))

    def cells(self, env_states: np.ndarray) -> np.ndarray:
        """(N,) int64 cell id of each frame (the bins as base-10 digits; 10^11 < 2^63)."""
        bins = self.bins(env_states)
        weights = NUM_BINS ** np.arange(bins.shape[1] - 1, -1, -1, dtype=np.int64)
        return bins @ weights


def count_cells(cells: np.ndarray) -> int:
    """Number of unique cells among ``cells`` (N,)."""
    return int(np.unique(np.asarray(cells)).size)


def cumulative_counts(cells: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Unique cells among the first ``at[k]`` frames of ``cells``, for each ``k``.

    Args:
        cells: (N,) cell ids, in data order.
        at: (K,) frame counts in ``[0, N]``.
    """
    cells = np.asarray(cells)
    at = np.asarray(at, dtype=np.int64)
    if at.size and (at.min() < 0 or at.max() > len(cells)):
        raise ValueError(f"at: expected frame counts in [0, {len(cells)}], got [{at.min()}, {at.max()}]")
    _, first = np.unique(cells, return_index=True)  # first occurrence of each cell
    return np.searchsorted(np.sort(first), at, side="left")


@dataclass(frozen=True)
class SourceCoverage:
    """One source's stretch of a cumulative coverage curve.

    Attributes:
        source: its name (``human``, ``cloned``, ``random``, ...).
        hours: (K,) cumulative hours of data at each curve point (all sources so far).
        cells: (K,) unique cells occupied by all data up to that point.
        new_cells: cells this source added on top of the data before it.
        new_cells_per_hour: ``new_cells`` / the source's hours.
    """

    source: str
    hours: np.ndarray
    cells: np.ndarray
    new_cells: int
    new_cells_per_hour: float

    def to_dict(self) -> dict:
        """JSON form."""
        return {
            "source": self.source,
            "hours": [round(float(h), 6) for h in self.hours],
            "cells": [int(c) for c in self.cells],
            "new_cells": self.new_cells,
            "new_cells_per_hour": round(self.new_cells_per_hour, 3),
        }


def coverage_curve(
    human: np.ndarray, others: dict[str, np.ndarray] | None = None, points: int = CURVE_POINTS
) -> list[SourceCoverage]:
    """Cumulative coverage: human first, then each source of ``others`` on top of human alone.

    Every source is measured on top of the human data only (not on top of each other), as the paper
    compares "human + cloned" with "human + random". Bins come from the human min/max.

    Args:
        human: (N, 11) environment states of human play, in recording order.
        others: name -> (M, 11) environment states of another source, in generation order.
        points: curve points per source.

    Returns:
        The human curve, then one curve per other source (continuing from the human end).
    """
    quantizer = Quantizer.from_reference(human)
    human_cells = quantizer.cells(human)
    curves = [_curve("human", human_cells, 0, points)]
    for name, states in (others or {}).items():
        stream = np.concatenate([human_cells, quantizer.cells(states)])
        curves.append(_curve(name, stream, len(human_cells), points))
    return curves


def _curve(name: str, cells: np.ndarray, start: int, points: int) -> SourceCoverage:
    at = np.unique(np.linspace(start, len(cells), points + 1).round().astype(np.int64))
    counts = cumulative_counts(cells, at)
    before = int(cumulative_counts(cells, np.array([start]))[0])
    new = int(counts[-1]) - before
    hours = (len(cells) - start) / FRAMES_PER_HOUR
    return SourceCoverage(name, at / FRAMES_PER_HOUR, counts, new, new / hours if hours > 0 else 0.0)


def load_env_states(root: str | Path, source: str | None = None) -> np.ndarray:
    """(N, 11) environment states of a LeRobotDataset (optionally only frames of one ``source``)."""
    from lerobot_play.rollout.columns import read_columns

    keys = (F.OBS_ENV_STATE,) + ((F.SOURCE_KEY,) if source is not None else ())
    cols = read_columns(root, keys)
    states = cols[F.OBS_ENV_STATE].astype(np.float64)
    if source is not None:
        states = states[cols[F.SOURCE_KEY].astype(str) == source]
    return states


def _as_states(env_states: np.ndarray, name: str) -> np.ndarray:
    x = np.asarray(env_states, dtype=np.float64)
    if x.ndim != 2:
        raise ValueError(f"{name}: expected an (N, D) array, got shape {x.shape}")
    if not np.isfinite(x).all():
        raise ValueError(f"{name}: expected finite values")
    return x


def main(argv: list[str] | None = None) -> None:
    """Print the coverage report of a human dataset and other sources as JSON."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--human", required=True, help="human play dataset root")
    parser.add_argument("--other", action="append", default=[], help="NAME=ROOT of another source")
    args = parser.parse_args(argv)
    others = {}
    for item in args.other:
        name, sep, root = item.partition("=")
        if not sep:
            parser.error(f"--other={item!r}: expected NAME=ROOT")
        others[name] = load_env_states(root)
    curves = coverage_curve(load_env_states(args.human, source="human"), others)
    print(json.dumps([c.to_dict() for c in curves], indent=1))


if __name__ == "__main__":
    main()
