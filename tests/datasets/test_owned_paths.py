"""The writer touches only what it created: a user's siblings survive, a planted lock symlink is refused."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from lerobot_play.datasets.atomic_dir import fallback_dir, recover_interrupted_swap, swap_into_place
from lerobot_play.datasets.owned_paths import OWNER_MARKER
from lerobot_play.datasets.writer import PlayDatasetWriter


def _write(root: Path, episodes: int = 1, resume: bool = False) -> None:
    with PlayDatasetWriter(root, producer="unit", resume=resume) as writer:
        for ep in range(episodes):
            writer.start_episode(seed=ep)
            for _ in range(5):
                writer.add_frame(np.zeros(8), np.zeros(11), np.zeros(8))
            writer.save_episode()


def _users_dir(path: Path) -> Path:
    path.mkdir()
    (path / "thesis.tex").write_text("years of work")
    return path


def test_a_users_dot_old_survives_a_refused_open(tmp_path):
    root = tmp_path / "ds"
    _write(root)
    old = _users_dir(tmp_path / "ds.old")
    with pytest.raises(FileExistsError, match="Nothing was changed"):
        PlayDatasetWriter(root, producer="unit")
    assert (old / "thesis.tex").read_text() == "years of work"


def test_a_users_dot_old_is_not_renamed_into_a_missing_output(tmp_path):
    old = _users_dir(tmp_path / "run.old")
    _write(tmp_path / "run")
    assert (old / "thesis.tex").read_text() == "years of work"
    assert not (tmp_path / "run" / "thesis.tex").exists()


def test_an_unmarked_fallback_dir_is_reported_not_deleted(tmp_path):
    target = tmp_path / "ds"
    target.mkdir()
    parked = _users_dir(fallback_dir(target))
    with pytest.raises(FileExistsError, match=rf"rm -r '{parked}'"):
        recover_interrupted_swap(target)
    assert (parked / "thesis.tex").exists()


def test_a_marked_fallback_dir_is_restored_after_a_crash_between_renames(tmp_path):
    target = tmp_path / "ds"
    parked = fallback_dir(target)
    parked.mkdir()
    (parked / "data.bin").write_text("published")
    (parked / OWNER_MARKER).write_text("")
    recover_interrupted_swap(target)  # target missing: the parked version comes back, unmarked
    assert (target / "data.bin").read_text() == "published" and not (target / OWNER_MARKER).exists()


def test_swap_never_publishes_the_marker(tmp_path):
    new, target = tmp_path / ".ds.next", tmp_path / "ds"
    for d in (new, target):
        d.mkdir()
    (new / OWNER_MARKER).write_text("")
    swap_into_place(new, target)
    assert not (target / OWNER_MARKER).exists() and not new.exists()


def test_a_symlinked_lock_is_refused_and_its_target_untouched(tmp_path):
    secret = tmp_path / "secrets.env"
    secret.write_text("TOKEN=abc")
    os.symlink(secret, tmp_path / ".ds.lock")
    with pytest.raises(FileExistsError, match="lock file .*ds.lock is a symlink"):
        PlayDatasetWriter(tmp_path / "ds", producer="unit")
    assert secret.read_text() == "TOKEN=abc"
    assert not (tmp_path / "ds").exists()


def test_an_unmarked_live_dir_is_reported_with_the_command(tmp_path):
    live = _users_dir(tmp_path / ".ds.live")
    with pytest.raises(FileExistsError, match=rf"no {OWNER_MARKER} marker.*rm -r '{live}'"):
        PlayDatasetWriter(tmp_path / "ds", producer="unit")
    assert (live / "thesis.tex").exists()


def test_an_empty_unmarked_work_dir_is_removed_and_a_full_one_kept(tmp_path):
    """A crash between a work directory's mkdir and its marker leaves it empty: the next open removes it."""
    _write(tmp_path / "ds")
    (tmp_path / ".ds.next").mkdir()
    _write(tmp_path / "ds", resume=True)
    assert not (tmp_path / ".ds.next").exists()
    live = _users_dir(tmp_path / ".ds.live")
    with pytest.raises(FileExistsError, match="Nothing was changed"):
        PlayDatasetWriter(tmp_path / "ds", producer="unit", resume=True)
    assert (live / "thesis.tex").read_text() == "years of work"


_CRASHING_CAMERA_RUN = textwrap.dedent(
    """
    import os, sys
    import numpy as np
    from lerobot_play.datasets.writer import PlayDatasetWriter
    writer = PlayDatasetWriter(sys.argv[1], producer="unit", camera_names=("side",), image_size=(16, 16))
    writer.start_episode(seed=0)
    for _ in range(3):
        writer.add_frame(np.zeros(8), np.zeros(11), np.zeros(8), {"side": np.zeros((16, 16, 3), np.uint8)})
    os._exit(0)  # a crash: no close, no cleanup
    """
)


def test_an_interrupted_camera_runs_leftovers_are_cleaned_by_the_next_open(tmp_path):
    root = tmp_path / "cams"
    subprocess.run([sys.executable, "-c", _CRASHING_CAMERA_RUN, str(root)], check=True, timeout=120)
    assert sorted(p.name for p in tmp_path.iterdir()) == [".cams.live", ".cams.lock"]
    _write(root)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cams"]
