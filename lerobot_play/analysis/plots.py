"""The project's figures, drawn with matplotlib: lines with error bars, plain bars, and bars with intervals.

Every figure has a title and axis labels with units, and its axes span the data (with a margin) rather than
a fixed range that would leave most of the plot empty: the value axis starts at 0 and ends just above the
largest value or error bar, capped by ``upper`` (100 for percentages). matplotlib is imported inside the
functions (through its object-oriented ``Figure`` API, with no pyplot state and no GUI backend), so
importing this module is free.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

FIGSIZE = (7.0, 4.2)
"""Inches: a line or bar figure (at ``DPI``: 700 x 420 px)."""
DPI = 100
"""Pixels per inch of the PNGs."""
HEADROOM = 1.08
"""The value axis ends this factor above the largest value (or error bar)."""
BAR_SLOT = 0.32
"""Inches of figure width per bar of a per-task chart (18 tasks + chains stay readable)."""


@dataclass
class Series:
    """One line: points (x, y) and optional symmetric errors (same length as ``y``)."""

    label: str
    x: list[float]
    y: list[float]
    err: list[float] = field(default_factory=list)


def _value_top(highest: float, upper: float | None) -> float:
    """The end of a value axis that starts at 0: above ``highest``, at most ``upper``, never 0."""
    if highest <= 0:  # nothing above 0: a small axis, not a zero-height one
        return 0.05 * upper if upper else 1.0
    return min(highest * HEADROOM, upper) if upper is not None else highest * HEADROOM


def _figure(title: str, xlabel: str, ylabel: str, figsize: tuple[float, float] = FIGSIZE):
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=DPI, layout="constrained")
    ax = fig.add_subplot()
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(axis="y", alpha=0.3)
    ax.set_axisbelow(True)
    return fig, ax


def line_chart(
    series: list[Series], path: Path, title: str, xlabel: str, ylabel: str, upper: float | None = None
) -> None:
    """Lines with markers (and error bars where given) to a PNG at ``path``.

    Args:
        series: the lines.
        path: the PNG to write.
        title, xlabel, ylabel: the figure's title and axis labels (with units).
        upper: the largest value the y axis may show (e.g. 100 for a percentage).

    Raises:
        ValueError: for no series, or a series with empty or mismatched lists, naming the series.
    """
    if not series:
        raise ValueError("line_chart: expected at least one series")
    for s in series:
        if not s.x or len(s.x) != len(s.y) or (s.err and len(s.err) != len(s.y)):
            raise ValueError(f"series {s.label!r}: expected equal, non-empty x/y(/err) lists")
    fig, ax = _figure(title, xlabel, ylabel)
    for s in series:
        ax.errorbar(s.x, s.y, yerr=s.err or None, label=s.label, marker="o", markersize=4, capsize=3)
    highest = max(y + (s.err[i] if s.err else 0.0) for s in series for i, y in enumerate(s.y))
    ax.set_ylim(0, _value_top(highest, upper))
    xs = [x for s in series for x in s.x]
    if min(xs) == max(xs):  # one point: a symmetric range around it instead of a zero-width axis
        ax.set_xlim(min(xs) - 0.5, max(xs) + 0.5)
    ax.legend(loc="best", fontsize="small")
    fig.savefig(path, format="png")


def bar_chart(bars: list[tuple[str, float]], path: Path, title: str, ylabel: str) -> None:
    """One labelled bar per (label, value) to a PNG at ``path``, each with its value written above it.

    Raises:
        ValueError: for no bars.
    """
    if not bars:
        raise ValueError("bar_chart: expected at least one bar")
    fig, ax = _figure(title, "", ylabel)
    labels, values = [b[0] for b in bars], [b[1] for b in bars]
    drawn = ax.bar(range(len(bars)), values, color=[f"C{i}" for i in range(len(bars))])
    ax.bar_label(drawn, fmt="%.4g", fontsize="small")
    ax.set_xticks(range(len(bars)), labels, rotation=20, ha="right")
    ax.set_ylim(0, _value_top(max(values), None))
    fig.savefig(path, format="png")


def interval_bar_chart(
    bars: Sequence[tuple[str, float, float, float]],
    path: Path,
    title: str,
    ylabel: str = "success (%)",
    xlabel: str = "",
    average: float | None = None,
    average_label: str = "average",
) -> None:
    """Bars of fractions with their confidence intervals as (asymmetric) error bars, drawn in percent.

    Args:
        bars: (label, rate, low, high), fractions in [0, 1]; an interval that misses its rate (a task
            average beside the interval of the pooled counts) draws as a one-sided error bar.
        path: the PNG to write.
        title, ylabel, xlabel: title and axis labels.
        average: a fraction drawn as a dashed line, or None.
        average_label: the dashed line's name in the legend (its value in percent is appended).

    Raises:
        ValueError: for no bars, or a bar with a value outside [0, 1].
    """
    if not bars:
        raise ValueError("interval_bar_chart: expected at least one bar")
    for label, rate, low, high in bars:
        if not all(0 <= v <= 1 for v in (rate, low, high)):
            raise ValueError(f"bar {label!r}: expected fractions in [0, 1], got {rate, low, high}")
    width = max(FIGSIZE[0], 1.5 + BAR_SLOT * len(bars))
    fig, ax = _figure(title, xlabel, ylabel, figsize=(width, FIGSIZE[1] + 1.0))
    rates = [100 * b[1] for b in bars]
    errors = [[100 * max(0.0, b[1] - b[2]) for b in bars], [100 * max(0.0, b[3] - b[1]) for b in bars]]
    ax.bar(range(len(bars)), rates, yerr=errors, capsize=3, color="C0", ecolor="0.15")
    ax.set_xticks(range(len(bars)), [b[0] for b in bars], rotation=90 if len(bars) > 6 else 0)
    ax.set_xlim(-0.6, len(bars) - 0.4)
    if average is not None:
        ax.axhline(100 * average, color="C3", linestyle="--", label=f"{average_label} {100 * average:.1f} %")
        ax.legend(loc="upper right", fontsize="small")
    ax.set_ylim(0, _value_top(max(100 * max(b[1], b[3]) for b in bars), 100.0))
    fig.savefig(path, format="png")
