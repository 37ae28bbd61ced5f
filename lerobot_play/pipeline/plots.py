"""Small PNG charts with Pillow (matplotlib is not in the venv): lines with optional error bars, and bars."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

WIDTH, HEIGHT = 640, 400  # px: whole image
MARGIN_LEFT, MARGIN_RIGHT, MARGIN_TOP, MARGIN_BOTTOM = 70, 170, 36, 50  # px: the legend sits on the right
TICKS = 5
"""Grid lines per axis."""
PALETTE = [(76, 114, 176), (221, 132, 82), (85, 168, 104), (196, 78, 82), (129, 114, 179), (147, 120, 96)]
BLACK, GRID = (20, 20, 20), (225, 225, 225)
ERROR_CAP = 4  # px: half-width of an error bar's caps


@dataclass
class Series:
    """One line: points (x, y) and optional symmetric errors (same length as ``y``)."""

    label: str
    x: list[float]
    y: list[float]
    err: list[float] = field(default_factory=list)


def _nice_max(value: float) -> float:
    if value <= 0:
        return 1.0
    for step in (1, 2, 2.5, 5, 10):
        scale = 10 ** int(f"{value:e}".split("e")[1])
        if step * scale >= value:
            return step * scale
    return value


class _Canvas:
    def __init__(self, title: str, xlabel: str, ylabel: str, xmax: float, ymax: float):
        from PIL import Image, ImageDraw, ImageFont

        self.image = Image.new("RGB", (WIDTH, HEIGHT), "white")
        self.draw = ImageDraw.Draw(self.image)
        self.font = ImageFont.load_default()
        self.xmax, self.ymax = _nice_max(xmax), _nice_max(ymax)
        self.x0, self.y0 = MARGIN_LEFT, HEIGHT - MARGIN_BOTTOM
        self.x1, self.y1 = WIDTH - MARGIN_RIGHT, MARGIN_TOP
        self.draw.text((MARGIN_LEFT, 8), title, fill=BLACK, font=self.font)
        for i in range(TICKS + 1):
            y = self.y0 - (self.y0 - self.y1) * i / TICKS
            self.draw.line([(self.x0, y), (self.x1, y)], fill=GRID)
            self.draw.text((4, y - 6), f"{self.ymax * i / TICKS:.4g}", fill=BLACK, font=self.font)
            x = self.x0 + (self.x1 - self.x0) * i / TICKS
            self.draw.text((x - 10, self.y0 + 6), f"{self.xmax * i / TICKS:.3g}", fill=BLACK, font=self.font)
        self.draw.rectangle([self.x0, self.y1, self.x1, self.y0], outline=BLACK)
        self.draw.text(((self.x0 + self.x1) // 2 - 30, HEIGHT - 22), xlabel, fill=BLACK, font=self.font)
        self.draw.text((4, MARGIN_TOP - 16), ylabel, fill=BLACK, font=self.font)

    def point(self, x: float, y: float) -> tuple[float, float]:
        return (
            self.x0 + (self.x1 - self.x0) * x / self.xmax,
            self.y0 - (self.y0 - self.y1) * y / self.ymax,
        )

    def legend(self, i: int, label: str, color: tuple[int, int, int]) -> None:
        y = MARGIN_TOP + 16 * i
        self.draw.rectangle([self.x1 + 10, y + 2, self.x1 + 20, y + 12], fill=color)
        self.draw.text((self.x1 + 26, y), label[:24], fill=BLACK, font=self.font)


def line_chart(
    series: list[Series], path: Path, title: str, xlabel: str, ylabel: str, ymax: float = 0
) -> None:
    """Lines with markers (and error bars where given) to a PNG at ``path``.

    Raises:
        ValueError: for empty series or mismatched lengths, naming the series.
    """
    for s in series:
        if not s.x or len(s.x) != len(s.y) or (s.err and len(s.err) != len(s.y)):
            raise ValueError(f"series {s.label!r}: expected equal, non-empty x/y(/err) lists")
    if not series:
        raise ValueError("line_chart: expected at least one series")
    top = max(max(y + (s.err[i] if s.err else 0) for i, y in enumerate(s.y)) for s in series)
    canvas = _Canvas(title, xlabel, ylabel, max(max(s.x) for s in series), max(ymax, top))
    for i, s in enumerate(series):
        color = PALETTE[i % len(PALETTE)]
        points = [canvas.point(x, y) for x, y in zip(s.x, s.y, strict=True)]
        if len(points) > 1:
            canvas.draw.line(points, fill=color, width=2)
        for k, (px, py) in enumerate(points):
            canvas.draw.ellipse([px - 3, py - 3, px + 3, py + 3], fill=color)
            if s.err:
                _, lo = canvas.point(0, s.y[k] - s.err[k])
                _, hi = canvas.point(0, s.y[k] + s.err[k])
                canvas.draw.line([(px, lo), (px, hi)], fill=color)
                canvas.draw.line([(px - ERROR_CAP, lo), (px + ERROR_CAP, lo)], fill=color)
                canvas.draw.line([(px - ERROR_CAP, hi), (px + ERROR_CAP, hi)], fill=color)
        canvas.legend(i, s.label, color)
    canvas.image.save(path)


def bar_chart(bars: list[tuple[str, float]], path: Path, title: str, ylabel: str) -> None:
    """One bar per (label, value) to a PNG at ``path``."""
    if not bars:
        raise ValueError("bar_chart: expected at least one bar")
    canvas = _Canvas(title, "", ylabel, 1.0, max(v for _, v in bars))
    slot = (canvas.x1 - canvas.x0) / len(bars)
    for i, (label, value) in enumerate(bars):
        color = PALETTE[i % len(PALETTE)]
        x = canvas.x0 + slot * (i + 0.2)
        _, top = canvas.point(0, value)
        canvas.draw.rectangle([x, top, x + slot * 0.6, canvas.y0], fill=color)
        canvas.legend(i, f"{label}: {value:.4g}", color)
    canvas.image.save(path)
