"""The writer touches only what it created: a user's siblings survive, a planted lock symlink is refused."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from lerobot_play.datasets import atomic_dir, owned_paths
from lerobot_play.datasets.atomic_dir import fallback_dir, recover_interrupted_swap, swap_into_place
from lerobot_play.datasets.owned_paths import OWNER_MARKER, clear_leftover, is_owned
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


def _killed(*args, **kwargs):
    raise KeyboardInterrupt("killed here")


def _published(path: Path, text: str) -> Path:
    path.mkdir()
    (path / "data.bin").write_text(text)
    return path


def test_a_crash_after_the_exchange_leaves_the_previous_version_marked(tmp_path, monkeypatch):
    target, new = _published(tmp_path / "ds", "v1"), _published(tmp_path / ".ds.next", "v2")
    (new / OWNER_MARKER).write_text("")
    monkeypatch.setattr(atomic_dir, "remove_owned", _killed)
    with pytest.raises(KeyboardInterrupt):
        swap_into_place(new, target)
    assert (target / "data.bin").read_text() == "v2" and not (target / OWNER_MARKER).exists()
    assert is_owned(new) and (new / "data.bin").read_text() == "v1"
    monkeypatch.undo()
    clear_leftover(new)  # what the next writer does: the leftover is the writer's own
    assert not new.exists()


def test_a_crash_before_the_exchange_leaves_the_published_version_whole(tmp_path, monkeypatch):
    target, new = _published(tmp_path / "ds", "v1"), _published(tmp_path / ".ds.next", "v2")
    (new / OWNER_MARKER).write_text("")
    monkeypatch.setattr(atomic_dir, "exchange_dirs", _killed)
    with pytest.raises(KeyboardInterrupt):
        swap_into_place(new, target)
    recover_interrupted_swap(target)  # the marker put in the published version is taken out again
    assert sorted(p.name for p in target.iterdir()) == ["data.bin"]
    assert (target / "data.bin").read_text() == "v1"


def test_removing_a_work_dir_keeps_its_marker_until_the_rest_is_gone(tmp_path, monkeypatch):
    work = _published(tmp_path / ".ds.live", "v1")
    (work / "meta").mkdir()
    (work / "meta" / "info.json").write_text("{}")
    (work / OWNER_MARKER).write_text("")
    monkeypatch.setattr(owned_paths.shutil, "rmtree", _killed)
    with pytest.raises(KeyboardInterrupt):
        owned_paths.remove_owned(work)
    assert is_owned(work)  # a kill part-way leaves a directory the next writer may still delete


def _fresh_dataset(path: Path, episodes: int) -> Path:
    (path / "meta").mkdir(parents=True)
    (path / "meta" / "info.json").write_text(json.dumps({"total_episodes": episodes}))
    return path


def test_an_unmarked_new_dataset_with_no_episodes_is_cleared(tmp_path):
    live = _fresh_dataset(tmp_path / ".ds.live", 0)  # a crash between LeRobot's create and the marker
    clear_leftover(live)
    assert not live.exists()


def test_an_unmarked_dataset_with_episodes_is_reported_not_deleted(tmp_path):
    live = _fresh_dataset(tmp_path / ".ds.live", 3)
    with pytest.raises(FileExistsError, match=rf"rm -r '{live}'"):
        clear_leftover(live)
    assert (live / "meta" / "info.json").is_file()
