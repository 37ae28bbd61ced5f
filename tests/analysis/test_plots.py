"""The figures: titled, labelled with units, error bars drawn, and value axes that span the data."""

import pytest

from lerobot_play.analysis import plots
from lerobot_play.analysis.plots import Series, bar_chart, interval_bar_chart, line_chart

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def saved(monkeypatch):
    """The figures the charts save, by path (the PNG is written as well)."""
    from matplotlib.figure import Figure

    figures = {}
    save = Figure.savefig

    def keep(fig, path, **kwargs):
        figures[path] = fig
        save(fig, path, **kwargs)

    monkeypatch.setattr(Figure, "savefig", keep)
    return figures


def test_line_chart_has_title_units_error_bars_and_a_fitted_axis(tmp_path, saved):
    path = tmp_path / "lines.png"
    series = [Series("a", [0.0, 1.0, 2.0], [10.0, 12.0, 14.0], [1.0, 1.0, 2.0]), Series("b", [0.0], [3.0])]
    line_chart(series, path, "Success vs play", "play added (h)", "success (%)", upper=100)
    assert path.read_bytes()[:8] == PNG_MAGIC
    ax = saved[path].axes[0]
    assert (ax.get_title(), ax.get_xlabel(), ax.get_ylabel()) == (
        "Success vs play",
        "play added (h)",
        "success (%)",
    )
    low, high = ax.get_ylim()
    assert low == 0 and 16 < high < 20  # just above the top error bar (14 + 2), not the 100 % cap
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["a", "b"]
    assert len(ax.containers[0].lines[2]) == 1  # the error-bar segments of "a"


def test_line_chart_caps_the_axis_and_widens_a_single_point(tmp_path, saved):
    path = tmp_path / "one.png"
    line_chart([Series("a", [2.0], [99.0], [5.0])], path, "t", "x (h)", "y (%)", upper=100)
    ax = saved[path].axes[0]
    assert ax.get_ylim() == (0, 100) and ax.get_xlim() == (1.5, 2.5)


def test_bar_chart_labels_every_bar(tmp_path, saved):
    path = tmp_path / "bars.png"
    bar_chart([("human", 120.0), ("cloned", 8.0)], path, "New cells per hour", "cells per hour (1/h)")
    ax = saved[path].axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["human", "cloned"]
    assert ax.get_ylabel() == "cells per hour (1/h)" and ax.get_ylim()[1] > 120


def test_interval_bars_draw_percent_with_asymmetric_errors_and_the_average(tmp_path, saved):
    path = tmp_path / "tasks.png"
    bars = [("open_drawer", 0.5, 0.2, 0.8), ("push_red", 0.0, 0.0, 0.3)]
    interval_bar_chart(bars, path, "Success per task", average=0.25)
    ax = saved[path].axes[0]
    assert [p.get_height() for p in ax.patches] == [50.0, 0.0]
    assert ax.get_ylim()[1] == pytest.approx(80 * plots.HEADROOM)  # above the highest interval, below 100
    assert "average 25.0 %" in [t.get_text() for t in ax.get_legend().get_texts()]
    assert ax.get_ylabel() == "success (%)"


def test_all_zero_data_still_gets_a_visible_axis(tmp_path, saved):
    path = tmp_path / "zero.png"
    interval_bar_chart([("a", 0.0, 0.0, 0.0)], path, "t")
    assert saved[path].axes[0].get_ylim() == (0, 5.0)


def test_bad_input_is_named(tmp_path):
    with pytest.raises(ValueError, match="at least one series"):
        line_chart([], tmp_path / "x.png", "t", "x", "y")
    with pytest.raises(ValueError, match="series 'a'"):
        line_chart([Series("a", [1.0], [])], tmp_path / "x.png", "t", "x", "y")
    with pytest.raises(ValueError, match="at least one bar"):
        bar_chart([], tmp_path / "x.png", "t", "y")
    with pytest.raises(ValueError, match="bar 'a'"):
        interval_bar_chart([("a", 1.5, 0.0, 1.0)], tmp_path / "x.png", "t")
