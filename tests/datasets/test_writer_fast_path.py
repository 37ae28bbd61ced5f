"""The writer's buffered episode path writes exactly the bits of LeRobot's per-frame ``add_frame`` path."""

from __future__ import annotations

import json
from pathlib import Path

import datasets
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from lerobot.datasets import dataset_writer

from lerobot_play.datasets import features as F
from lerobot_play.datasets.arrow_columns import to_arrow
from lerobot_play.datasets.writer import PlayDatasetWriter


def _record(root: Path, buffered: bool, episodes: list[list[tuple]], use_arrow_columns: bool = True) -> None:
    with PlayDatasetWriter(root, producer="unit", use_arrow_columns=use_arrow_columns) as writer:
        writer._buffered = buffered
        for ep, frames in enumerate(episodes):
            writer.start_episode(seed=1000 + ep, source="human" if ep % 2 else "random")
            for frame in frames:
                writer.add_frame(*frame)
            writer.save_episode()


def _episodes(rng: np.random.Generator) -> list[list[tuple]]:
    # float64 inputs that need rounding to float32, float32 inputs, lists; one episode longer than the
    # initial row buffer (2048) so it grows
    out = []
    for n in (7, 2100, 31):
        frames = []
        for i in range(n):
            s, e, a = rng.normal(size=F.STATE_DIM), rng.normal(size=F.ENV_DIM), rng.normal(size=F.ACTION_DIM)
            if i % 3 == 1:
                s, e, a = s.astype(np.float32), e.astype(np.float32), a.astype(np.float32)
            elif i % 3 == 2:
                s, a = s.tolist(), a.reshape(1, -1)
            frames.append((s, e, a))
        out.append(frames)
    return out


def _assert_same_files(fast: Path, slow: Path) -> None:
    files = sorted(p.relative_to(slow) for p in slow.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(fast) for p in fast.rglob("*") if p.is_file())
    for rel in files:
        if rel.name == "stats.json":  # LeRobot orders its keys by a set (hash seed), compare parsed
            assert json.loads((fast / rel).read_text()) == json.loads((slow / rel).read_text())
        elif rel.suffix == ".parquet" and rel.parts[0] == "meta":
            assert pq.read_table(fast / rel).equals(pq.read_table(slow / rel)), rel
        else:
            assert (fast / rel).read_bytes() == (slow / rel).read_bytes(), rel


def test_buffered_path_is_bit_identical_to_per_frame_path(tmp_path):
    episodes = _episodes(np.random.default_rng(0))
    fast, slow = tmp_path / "fast", tmp_path / "slow"
    _record(fast, True, episodes)
    _record(slow, False, episodes)
    _assert_same_files(fast, slow)


@pytest.mark.parametrize("buffered", [True, False])
def test_arrow_columns_write_the_bits_of_lerobots_own_encoding(tmp_path, buffered):
    episodes = _episodes(np.random.default_rng(1))
    fast, slow = tmp_path / "arrow", tmp_path / "stock"
    _record(fast, buffered, episodes)
    _record(slow, buffered, episodes, use_arrow_columns=False)
    _assert_same_files(fast, slow)
    assert dataset_writer.datasets is datasets  # the module is restored after every save


def test_arrow_conversion_takes_plain_columns_only():
    value, vector = datasets.Value("float32"), datasets.List(datasets.Value("float32"), length=3)
    assert to_arrow(np.zeros(4), value).type == pa.float64()  # cast to float32 by datasets itself
    assert to_arrow(np.zeros((4, 3), np.float32), vector).type == pa.list_(pa.float32(), 3)
    assert to_arrow(np.array(["a", "b"]), datasets.Value("string")).to_pylist() == ["a", "b"]
    assert to_arrow(np.zeros((4, 2)), vector) is None  # wrong length: left to datasets' own checks
    assert to_arrow(np.zeros((4, 3)), value) is None
    assert to_arrow([{"a": 1}], datasets.Value("int64")) is None
    assert to_arrow(np.array(["a", 3], dtype=object), datasets.Value("string")) is None
    assert to_arrow(np.zeros((2, 4, 4, 3), np.uint8), datasets.Image()) is None


@pytest.mark.filterwarnings("ignore:overflow encountered in cast")
@pytest.mark.parametrize("buffered", [True, False])
def test_bad_frames_are_rejected_on_both_paths(tmp_path, buffered):
    with PlayDatasetWriter(tmp_path / "play") as writer:
        writer._buffered = buffered
        writer.start_episode(seed=0)
        with pytest.raises(ValueError, match=r"state has shape \(9,\), expected \(8,\)"):
            writer.add_frame(np.zeros(9), np.zeros(11), np.zeros(8))
        with pytest.raises(ValueError, match="environment_state contains NaN or inf"):
            writer.add_frame(np.zeros(8), np.r_[np.zeros(10), np.inf], np.zeros(8))
        with pytest.raises(ValueError, match="action contains NaN or inf"):
            writer.add_frame(np.zeros(8), np.zeros(11), np.full(8, 1e39))  # overflows float32
        writer.add_frame(np.zeros(8), np.zeros(11), np.zeros(8))
        assert writer.pending_frames == 1
        writer.save_episode()
    from lerobot.datasets import LeRobotDataset

    assert len(LeRobotDataset("local/play", root=tmp_path / "play")) == 1
