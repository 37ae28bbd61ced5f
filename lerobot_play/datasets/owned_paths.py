"""The paths the dataset writer makes beside an output, and the rules that keep it off everything else.

Beside ``DIR`` the writer creates ``.DIR.live/``, ``.DIR.next/``, ``.DIR.lerobot-play-old/`` (the non-atomic
swap fallback) and the lock file ``.DIR.lock``. A directory counts as the writer's own only when it holds
the marker file :data:`OWNER_MARKER`; the writer deletes nothing else, except the two things a crash
before the marker can leave, which hold no data: an empty directory, and a new LeRobot dataset with no
episodes. Any other leftover without the marker is reported with the command that removes it, never removed.
A marked directory loses its marker last (:func:`remove_owned`), and the published version is marked before
it is moved aside, so a kill at any point leaves only directories that the next writer may delete.

The lock file is opened without following a symlink and without truncating (``O_NOFOLLOW``, no
``O_TRUNC``), so a symlink planted at ``.DIR.lock`` is refused and its target is left untouched. A clean
close deletes the lock file while it still holds the lock; one left by a crash is reused by the next writer.
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import shutil
import stat
from pathlib import Path

OWNER_MARKER = ".lerobot-play-owned"
"""File inside a work directory that marks it as created by the dataset writer."""

_MARKER_TEXT = "created by lerobot-play's dataset writer; safe to delete together with this directory\n"


def mark_owned(directory: Path) -> None:
    """Put the ownership marker into ``directory`` (which the caller has just created)."""
    (directory / OWNER_MARKER).write_text(_MARKER_TEXT)


def unmark(directory: Path) -> None:
    """Remove the ownership marker from ``directory`` (before it becomes a user-visible dataset)."""
    (directory / OWNER_MARKER).unlink(missing_ok=True)


def is_owned(directory: Path) -> bool:
    """Whether ``directory`` is a real directory (not a symlink) holding the ownership marker file."""
    marker = directory / OWNER_MARKER
    return directory.is_dir() and not directory.is_symlink() and marker.is_file() and not marker.is_symlink()


def remove_owned(directory: Path) -> None:
    """Delete the marked ``directory`` with its marker last, so a crash part-way leaves it still marked."""
    for entry in directory.iterdir():
        if entry.name == OWNER_MARKER:
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry)
        else:
            entry.unlink()
    unmark(directory)
    directory.rmdir()


def _is_fresh_dataset(directory: Path) -> bool:
    """Whether ``directory`` holds only the ``meta/info.json`` of a LeRobot dataset with no episodes.

    That is what a crash between ``LeRobotDataset.create`` and the writer's marker leaves; deleting it
    loses no data.
    """
    info = directory / "meta" / "info.json"
    files = [Path(root) / name for root, _, names in os.walk(directory) for name in names]
    if files != [info] or directory.is_symlink() or info.is_symlink():
        return False
    try:
        return json.loads(info.read_text()).get("total_episodes") == 0
    except (OSError, ValueError, AttributeError):
        return False


def _is_empty_dir(directory: Path) -> bool:
    """Whether ``directory`` is a real directory (not a symlink) with nothing in it."""
    return directory.is_dir() and not directory.is_symlink() and next(directory.iterdir(), None) is None


def clear_leftover(directory: Path) -> None:
    """Delete ``directory`` if it is the writer's own leftover or empty; refuse (and name the fix) if not.

    An empty directory, or one holding only a new dataset's ``meta/info.json`` with no episodes, is what a
    crash between creating a work directory and writing its marker leaves; removing it loses nothing.

    Only call this while holding the output's lock: then no live writer uses ``directory``.

    Raises:
        FileExistsError: ``directory`` exists without the ownership marker.
    """
    if not os.path.lexists(directory):
        return
    if _is_empty_dir(directory):  # a crash between its mkdir and its marker; removing it loses nothing
        directory.rmdir()
        return
    if _is_fresh_dataset(directory):
        shutil.rmtree(directory)
        return
    if not is_owned(directory):
        raise FileExistsError(
            f"{directory} exists but has no {OWNER_MARKER} marker, so lerobot-play did not create it and "
            f"leaves it alone; if it is not yours to keep, remove it (rm -r '{directory}') and run again. "
            "Nothing was changed."
        )
    remove_owned(directory)


def acquire_lock(path: Path) -> int:
    """Open ``path`` as a lock file and take an exclusive ``flock`` on it; returns the open descriptor.

    Raises:
        FileExistsError: ``path`` is a symlink or not a regular file (it is left untouched).
        RuntimeError: another process holds the lock.
    """
    while True:
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC | os.O_NONBLOCK, 0o644)
        except OSError as err:
            if err.errno in (errno.ELOOP, errno.EMLINK) or os.path.islink(path):
                raise FileExistsError(
                    f"lock file {path} is a symlink; lerobot-play never follows or truncates one. Remove the "
                    f"link (rm '{path}') and run again. Nothing was changed."
                ) from None
            raise
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            os.close(fd)
            raise FileExistsError(
                f"lock file {path} is not a regular file; remove it (rm '{path}') and run again. Nothing was changed."
            )
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise RuntimeError(f"another writer holds {path}") from None
        try:  # the file may have been deleted (a writer closing) between our open and flock: try again
            same = os.stat(path, follow_symlinks=False).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            return fd
        os.close(fd)


def release_lock(fd: int, path: Path) -> None:
    """Delete the lock file (still holding the lock, so no other writer is between open and flock) and close."""
    try:
        if os.stat(path, follow_symlinks=False).st_ino == os.fstat(fd).st_ino:
            os.unlink(path)
    except FileNotFoundError:
        pass
    finally:
        os.close(fd)
