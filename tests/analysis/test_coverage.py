"""The coverage metric (quantised env-state cells) on hand-built states."""

import numpy as np
import pytest

from lerobot_play.analysis.coverage import (
    FRAMES_PER_HOUR,
    NUM_BINS,
    Quantizer,
    count_cells,
    coverage_cells,
    coverage_curve,
    cumulative_counts,
)


def test_quantizer_bins_below_inner_above():
    q = Quantizer.from_reference(np.array([[0.0, 5.0], [8.0, 5.0]]))
    x = np.array([[-0.1, 5.0], [0.0, 5.0], [0.99, 4.0], [1.0, 6.0], [7.99, 5.0], [8.0, 5.0], [8.01, 5.0]])
    assert q.bins(x).tolist() == [[0, 1], [1, 1], [1, 0], [2, 9], [8, 1], [8, 1], [9, 1]]
    assert q.cells(x).tolist() == [1, 11, 10, 29, 81, 81, 91]  # base-10 digits of the bins
    assert NUM_BINS == 10
    with pytest.raises(ValueError, match="dims"):
        q.bins(np.zeros((2, 3)))


def test_cumulative_coverage_counts_new_cells_per_source():
    human = np.array(
        [[0.0], [1.0], [2.0], [3.0], [4.0], [5.0], [6.0], [7.0], [8.0]] * 2
    )  # 8 inner cells, twice
    repeat = np.array([[0.5], [7.5]] * 9)  # nothing new
    novel = np.array([[-1.0], [9.0], [-2.0], [4.2]])  # below, above, below again, inner (old)
    curves = coverage_curve(human, {"repeat": repeat, "novel": novel}, points=4)
    assert [c.source for c in curves] == ["human", "repeat", "novel"]
    assert curves[0].cells[-1] == 8 and curves[0].new_cells == 8
    assert curves[1].new_cells == 0 and curves[1].cells[-1] == 8
    assert curves[2].new_cells == 2 and curves[2].cells[-1] == 10
    assert curves[2].new_cells_per_hour == pytest.approx(2 / (4 / FRAMES_PER_HOUR))
    assert curves[2].hours[0] == pytest.approx(len(human) / FRAMES_PER_HOUR)  # stacked on top of human


def test_cumulative_counts_is_count_of_prefixes():
    rng = np.random.default_rng(0)
    cells = rng.integers(0, 30, size=200)
    at = np.array([0, 1, 17, 100, 200])
    assert cumulative_counts(cells, at).tolist() == [count_cells(cells[:k]) if k else 0 for k in at]


def test_quantize_uses_eight_inner_bins_plus_outer_bins():
    ref = np.array([[0.0], [8.0]])
    bins = Quantizer(ref.min(0), ref.max(0)).bins(
        np.array([[-1.0], [0.0], [0.99], [1.0], [7.99], [8.0], [9.0]])
    )
    assert bins.ravel().tolist() == [0, 1, 1, 2, 8, 8, 9]
    assert Quantizer.from_reference(ref).bins(ref).ravel().tolist() == [
        1,
        8,
    ]  # own min/max: no outer bins occupied


def test_coverage_counts_unique_cells():
    x = np.array([[0.0, 0.0], [0.01, 0.0], [1.0, 1.0], [0.5, 1.0]])
    assert coverage_cells(x) == 3  # the first two share a cell
    assert (
        coverage_cells(x, reference=np.array([[0.0, 0.0], [0.5, 0.5]])) == 3
    )  # (1,1) falls in the "above" bins
