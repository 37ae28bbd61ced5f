"""Directory-level atomic publishing: hard-link snapshots and an atomic swap of two directories.

The crash-safe writer (:mod:`lerobot_play.datasets.writer`) keeps a *live* LeRobot dataset in a hidden
sibling directory and, after every completed episode, publishes a consistent copy of it at the
user-visible path. Publishing must be atomic: a reader (or a crash) must see either the previous
complete dataset or the new one, never a mix. This module provides the two primitives:

- :func:`snapshot_tree` builds the copy cheaply: files that LeRobot never rewrites once closed (parquet
  shards, mp4 files) are hard-linked; small files LeRobot rewrites in place (``info.json``,
  ``stats.json``, ``tasks.parquet``) are copied, so later in-place writes to the live dataset cannot
  leak into a published snapshot through a shared inode.
- :func:`swap_into_place` publishes it with one ``renameat2(RENAME_EXCHANGE)`` system call on Linux
  (atomic: the path always names a complete directory). Where that call is unavailable it falls back
  to two renames through the hidden, marked ``.<target>.lerobot-play-old`` directory; the short window in
  between is repaired by :func:`recover_interrupted_swap`.

Only directories this module or the writer created are ever deleted: ``new`` and the fallback directory
(:mod:`lerobot_play.datasets.owned_paths` marks it). A user's ``<target>.old`` or any other sibling is
never touched.
"""

from __future__ import annotations

import ctypes
import errno
import os
import shutil
from pathlib import Path

from lerobot_play.datasets.owned_paths import OWNER_MARKER, is_owned, mark_owned, remove_owned, unmark

_AT_FDCWD = -100
_RENAME_EXCHANGE = 2
_OLD_SUFFIX = ".lerobot-play-old"

_libc: ctypes.CDLL | bool | None = None  # False: no libc here


def _renameat2():
    global _libc  # lazy, process-wide handle to libc
    if _libc is None:
        try:
            _libc = ctypes.CDLL(None, use_errno=True)
        except OSError:  # pragma: no cover  (non-POSIX)
            _libc = False
    return getattr(_libc, "renameat2", None) if _libc else None


def exchange_dirs(a: Path, b: Path) -> bool:
    """Atomically exchange two existing directories (Linux ``renameat2(RENAME_EXCHANGE)``).

    Returns:
        True if the exchange happened; False if the platform or filesystem does not support it.

    Raises:
        OSError: for any other failure (missing path, permissions, ...).
    """
    fn = _renameat2()
    if fn is None:
        return False
    if fn(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.EINVAL, errno.ENOSYS, errno.ENOTSUP):
        return False
    raise OSError(err, f"renameat2(RENAME_EXCHANGE) of {a} and {b} failed: {os.strerror(err)}")


def fallback_dir(target: Path) -> Path:
    """Where the non-atomic fallback of :func:`swap_into_place` parks the previous version of ``target``."""
    return target.with_name(f".{target.name}{_OLD_SUFFIX}")


def swap_into_place(new: Path, target: Path) -> None:
    """Make ``new`` appear at ``target`` atomically and delete whatever ``target`` held before.

    Args:
        new: a complete directory on the same filesystem as ``target``, made by the caller; its
            ownership marker (if any) is removed once it is ``target``.
        target: the published path; may not exist yet.
    """
    if not target.exists():
        os.rename(new, target)  # atomic: target did not exist
        unmark(target)
        return
    old = fallback_dir(target)
    recover_interrupted_swap(target)  # a marked leftover goes; anything else at `old` stops us here
    # The previous version is marked before it moves, so whatever a crash interrupts, the directory it
    # leaves at `new` or `old` carries the marker and the next writer may delete it. A crash before the
    # `unmark` below leaves the marker file in `target`: recover_interrupted_swap removes it.
    mark_owned(target)
    if exchange_dirs(new, target):
        unmark(target)
        remove_owned(new)  # `new` now names the previous version, which this call just moved there
        return
    os.rename(target, old)  # window: target missing until the next rename (see recover_interrupted_swap)
    os.rename(new, target)
    unmark(target)
    remove_owned(old)


def recover_interrupted_swap(target: Path) -> None:
    """Repair the non-atomic fallback of :func:`swap_into_place` after a crash between its renames.

    With ``target`` missing, the parked previous version is renamed back (nothing is deleted). With
    ``target`` present, the parked copy is deleted only if it carries the ownership marker, and a marker
    left in ``target`` itself (a crash just before or after the exchange) is removed.

    Raises:
        FileExistsError: the fallback path exists beside ``target`` but is not marked as the writer's own.
    """
    old = fallback_dir(target)
    if target.is_dir() and not target.is_symlink():
        unmark(target)
    if not os.path.lexists(old):
        return
    if os.path.lexists(target):
        if not is_owned(old):
            raise FileExistsError(
                f"{old} exists but has no {OWNER_MARKER} marker, so lerobot-play leaves it alone; if it is not "
                f"yours to keep, remove it (rm -r '{old}') and run again. Nothing was changed."
            )
        remove_owned(old)
    elif old.is_dir() and not old.is_symlink():
        os.rename(old, target)
        unmark(target)


def snapshot_tree(src: Path, dst: Path, include: tuple[str, ...], link_under: tuple[str, ...]) -> None:
    """Copy the top-level entries ``include`` of ``src`` into a new directory ``dst``.

    Args:
        src: directory to snapshot.
        dst: destination; must not exist. It is created with the ownership marker in it
            (:func:`lerobot_play.datasets.owned_paths.mark_owned`) before anything is copied.
        include: top-level names of ``src`` to take (e.g. ``("meta", "data", "videos")``); missing ones
            are skipped.
        link_under: relative directory prefixes whose files are immutable once written; they are
            hard-linked. Every other file is copied.
    """
    dst.mkdir(parents=True)
    mark_owned(dst)
    for top in include:
        top_src = src / top
        if not top_src.exists():
            continue
        for dirpath, _, filenames in os.walk(top_src):
            rel_dir = Path(dirpath).relative_to(src)
            (dst / rel_dir).mkdir(parents=True, exist_ok=True)
            linkable = any(rel_dir.as_posix().startswith(p) for p in link_under)
            for name in filenames:
                if linkable:
                    os.link(Path(dirpath) / name, dst / rel_dir / name)
                else:
                    shutil.copy2(Path(dirpath) / name, dst / rel_dir / name)
