"""State-space coverage of play data, the paper's measure: unique occupied cells of the quantised env state.

Each of the 11 environment dims (block pose, door, drawer, buttons) is quantised into ``NUM_BINS`` = 10
bins: ``INNER_BINS`` = 8 equal bins between the HUMAN data's min and max of that dim, plus one bin below
the min and one above the max. A frame is one cell of the 10^11 grid; coverage is the number of unique
cells occupied. :func:`coverage_curve` counts them cumulatively over hours of data, human first, then each
other source on top, and gives the new cells per hour of each source.

The metric is pure numpy. :func:`load_sources` reads the env states of LeRobotDatasets (split by their
per-frame ``source`` column) through their Arrow table, and :func:`coverage_report` writes the figure and
the JSON report that ``lerobot-play coverage`` and the pipeline's coverage stage produce.
"""

from __future__ import annotations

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
HUMAN = "human"
"""The source whose min/max define the bins and whose curve comes first."""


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


def coverage_cells(env_states: np.ndarray, reference: np.ndarray | None = None) -> int:
    """Unique cells that ``env_states`` (N, D) occupies, with bins from ``reference`` (default: itself)."""
    quantizer = Quantizer.from_reference(env_states if reference is None else reference)
    return count_cells(quantizer.cells(env_states))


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


def _as_states(env_states: np.ndarray, name: str) -> np.ndarray:
    x = np.asarray(env_states, dtype=np.float64)
    if x.ndim != 2:
        raise ValueError(f"{name}: expected an (N, D) array, got shape {x.shape}")
    if not np.isfinite(x).all():
        raise ValueError(f"{name}: expected finite values")
    return x


def _label(root: Path, source: str, duplicates: bool) -> str:
    name = root.parent.name if root.name == "dataset" else root.name
    return f"{source} ({name})" if duplicates else source


def load_sources(roots: list[Path]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(human env states, label -> env states of every other source) from the datasets at ``roots``.

    Frames are split by their ``source`` column. The human frames come from the first dataset that has
    any: later datasets' human frames are the same play (e.g. in a merged human + cloned dataset) and are
    not counted twice. A source found in several datasets is labelled ``source (dataset name)``.

    Raises:
        ValueError: when no dataset has human frames, naming the datasets.
    """
    from lerobot_play.rollout.columns import read_columns

    human, parts = None, []
    for root in roots:
        cols = read_columns(root, (F.OBS_ENV_STATE, F.SOURCE_KEY))
        states, sources = cols[F.OBS_ENV_STATE].astype(np.float64), cols[F.SOURCE_KEY].astype(str)
        for source in dict.fromkeys(sources.tolist()):  # first-appearance order
            picked = states[sources == source]
            if source == HUMAN:
                human = picked if human is None else human
            else:
                parts.append((root, source, picked))
    if human is None:
        raise ValueError(
            f"datasets {[str(r) for r in roots]}: no frame has source 'human' (the bin reference)"
        )
    counts: dict[str, int] = {}
    for _, source, _ in parts:
        counts[source] = counts.get(source, 0) + 1
    return human, {_label(root, s, counts[s] > 1): x for root, s, x in parts}


def rate_path(png: Path) -> Path:
    """Where :func:`coverage_report` draws the new-cells-per-hour bars next to the curves at ``png``."""
    return png.with_name(png.stem + "_rate.png")


def coverage_report(roots: list[Path], png: Path, json_path: Path) -> list[dict]:
    """Coverage curves of the datasets at ``roots``, split by source: PNG (+ ``_rate.png``) and JSON.

    Returns:
        The curves as JSON dicts (:meth:`SourceCoverage.to_dict`).
    """
    from lerobot_play.analysis.plots import Series, bar_chart, line_chart

    human, other_states = load_sources([Path(r) for r in roots])
    curves = [c.to_dict() for c in coverage_curve(human, other_states)]
    png, json_path = Path(png), Path(json_path)
    png.parent.mkdir(parents=True, exist_ok=True)
    series = [Series(c["source"], c["hours"], [float(v) for v in c["cells"]]) for c in curves]
    line_chart(
        series, png, "State-space coverage of play", "hours of play (h)", "unique env-state cells (count)"
    )
    rates = [(c["source"], c["new_cells_per_hour"]) for c in curves]
    bar_chart(
        rates, rate_path(png), "New env-state cells per hour of each source", "new cells per hour (1/h)"
    )
    json_path.write_text(json.dumps(curves, indent=1))
    return curves


def format_table(curves: list[dict]) -> str:
    """Markdown table: source, hours, cells at its end, new cells, new cells per hour."""
    rows = [
        "| source | hours | cells (cumulative) | new cells | new cells / hour |",
        "|---|---:|---:|---:|---:|",
    ]
    for c in curves:
        hours = c["hours"][-1] - c["hours"][0] if c["source"] != HUMAN else c["hours"][-1]
        rows.append(
            f"| {c['source']} | {hours:.3f} | {c['cells'][-1]} | {c['new_cells']} | {c['new_cells_per_hour']:.1f} |"
        )
    return "\n".join(rows) + "\n"
