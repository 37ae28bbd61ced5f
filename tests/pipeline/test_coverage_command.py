"""``lerobot-play coverage`` on constructed play datasets with known cell counts."""

import json

import numpy as np
import pytest

from lerobot_play.analysis.coverage import coverage_curve
from lerobot_play.datasets import features as F
from lerobot_play.datasets.writer import PlayDatasetWriter
from lerobot_play.scripts.coverage import main

HUMAN_FRAMES = 40


def _human_states() -> np.ndarray:
    """Dim 0 sweeps [0, 1] (8 inner bins -> 8 cells); the other dims are constant (one bin)."""
    x = np.zeros((HUMAN_FRAMES, F.ENV_DIM), dtype=np.float32)
    x[:, 0] = np.linspace(0.0, 1.0, HUMAN_FRAMES)
    return x


def _cloned_states() -> np.ndarray:
    """Two cells outside the human range (below, above), and frames in cells human play already has."""
    x = np.zeros((12, F.ENV_DIM), dtype=np.float32)
    x[:4, 0], x[4:8, 0], x[8:, 0] = -0.5, 1.5, 0.5
    return x


def _write(root, episodes: list[tuple[str, np.ndarray]]) -> None:
    with PlayDatasetWriter(root, source=episodes[0][0], producer="test") as writer:
        for seed, (source, states) in enumerate(episodes):
            writer.start_episode(seed, source=source)
            for env_state in states:
                writer.add_frame(
                    np.zeros(F.STATE_DIM, np.float32), env_state, np.zeros(F.ACTION_DIM, np.float32)
                )
            writer.save_episode()


@pytest.fixture(scope="module")
def datasets(tmp_path_factory):
    base = tmp_path_factory.mktemp("coverage")
    human, cloned = _human_states(), _cloned_states()
    _write(base / "human", [("human", human[:20]), ("human", human[20:])])
    _write(base / "cloned_run" / "dataset", [("cloned", cloned)])
    _write(base / "mixed", [("human", human[:20]), ("human", human[20:]), ("cloned", cloned)])
    return base


def test_coverage_of_separate_datasets(datasets, tmp_path, capsys):
    png = tmp_path / "cov.png"
    main([str(datasets / "human"), f"--datasets=[{datasets / 'cloned_run' / 'dataset'}]", f"--output={png}"])
    curves = json.loads(png.with_suffix(".json").read_text())
    assert [c["source"] for c in curves] == ["human", "cloned"]
    assert curves[0]["cells"][-1] == 8 and curves[0]["new_cells"] == 8
    assert curves[1]["new_cells"] == 2 and curves[1]["cells"][-1] == 10
    hours = 12 / (30 * 3600)
    assert curves[1]["new_cells_per_hour"] == pytest.approx(2 / hours, rel=1e-3)
    expected = [c.to_dict() for c in coverage_curve(_human_states(), {"cloned": _cloned_states()})]
    assert curves == json.loads(json.dumps(expected))
    for path in (png, tmp_path / "cov_rate.png"):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out = capsys.readouterr().out
    assert "| cloned |" in out and "wrote" in out


def test_merged_dataset_split_by_source_gives_the_same_curves(datasets, tmp_path):
    main([str(datasets / "mixed"), f"--output={tmp_path / 'a.png'}"])
    main(
        [str(datasets / "human"), str(datasets / "cloned_run" / "dataset"), f"--output={tmp_path / 'b.png'}"]
    )
    assert json.loads((tmp_path / "a.json").read_text()) == json.loads((tmp_path / "b.json").read_text())


def test_coverage_errors(datasets, tmp_path):
    with pytest.raises(SystemExit, match="at least one dataset"):
        main([f"--output={tmp_path / 'x.png'}"])
    with pytest.raises(SystemExit, match="not a LeRobotDataset root"):
        main([str(tmp_path)])
    with pytest.raises(SystemExit, match="no frame has source 'human'"):
        main([str(datasets / "cloned_run" / "dataset"), f"--output={tmp_path / 'x.png'}"])
