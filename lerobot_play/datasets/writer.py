"""Crash-safe, fast episode writer for play datasets (LeRobotDataset v3), used by every producer.

Layout on disk, for ``root=DIR``::

    DIR/                 the published dataset: always a complete, finalized LeRobotDataset
    .DIR.live/           the dataset being written (LeRobot's own writer works here)
    .DIR.next/           a snapshot being published (exists for milliseconds)
    .DIR.lock            flock: one writer per DIR (deleted by a clean close)

The writer deletes only directories it created and marked (:mod:`lerobot_play.datasets.owned_paths`): a
crashed run's ``.DIR.live`` / ``.DIR.next`` are cleaned by the next writer, unmarked ones are reported with
the command that removes them, and no other sibling of ``DIR`` (a user's ``DIR.old``, say) is touched.

How an episode is committed (:meth:`PlayDatasetWriter.save_episode`):

1. ``save_episode`` on the live dataset, then its two parquet writers are closed, so every shard has a
   footer. Each episode therefore gets its own data / episodes-metadata / video file (the file-size
   limits are lowered in memory while saving, see :func:`sealed_save`), and a file is never written
   again once closed.
2. The live dataset is snapshotted into ``.DIR.next`` (hard links for the immutable shards, copies for
   ``info.json``, ``stats.json``, ``tasks.parquet``) and swapped into ``DIR`` with one atomic
   ``renameat2(RENAME_EXCHANGE)`` (:mod:`lerobot_play.datasets.atomic_dir`).

So Ctrl-C or ``kill -9`` at any point leaves ``DIR`` loadable by stock
``LeRobotDataset(repo_id, root=DIR)`` with every completed episode; only the episode in progress is lost.
On restart the live copy is rebuilt from ``DIR`` (``resume=True``), or the writer refuses to touch an
existing dataset (``resume=False``). Power loss is not covered (nothing is fsync'ed).

Every frame also gets ``observation.block_rotation``, the block's orientation without wraps or gimbal lock
(:data:`features.OBS_BLOCK_ROTATION`), computed here from the frame's stored (float32) block Euler angles by
``state.block_rotation_feature``: every producer passes through :meth:`PlayDatasetWriter.add_frame`.

Per-frame provenance columns (they survive LeRobot's merge tools, unlike sidecar files): ``source``
(human / cloned / random, from :mod:`features`), ``episode_seed`` (the seed of the scene reset the
episode started from), ``producer`` (which operator or policy checkpoint made it), ``behaviour`` and
``attempt_index`` (what the producer was doing: the scripted operator's behaviour and its index in the run,
given per frame to :meth:`PlayDatasetWriter.add_frame`; else the writer's ``behaviour`` and -1). Per dataset, the
predicate version in ``meta/info.json`` and the run log ``meta/provenance.json``
(:mod:`lerobot_play.datasets.provenance`).
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import signal
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.datasets import provenance as P
from lerobot_play.datasets.arrow_columns import arrow_columns
from lerobot_play.datasets.atomic_dir import recover_interrupted_swap, snapshot_tree, swap_into_place
from lerobot_play.datasets.owned_paths import acquire_lock, clear_leftover, mark_owned, release_lock
from lerobot_play.datasets.verify import verify_for_append
from lerobot_play.envs.playroom.state import block_rotation_feature

if TYPE_CHECKING:
    from lerobot.datasets import LeRobotDataset

logger = logging.getLogger(__name__)

EPISODE_SEED_KEY = F.EPISODE_SEED_KEY  # re-exported: callers import the provenance keys from here too
PRODUCER_KEY = F.PRODUCER_KEY
BEHAVIOUR_KEY = F.BEHAVIOUR_KEY
ATTEMPT_INDEX_KEY = F.ATTEMPT_INDEX_KEY

PLAY_TASK = "play"
"""The LeRobot task string of every play frame (task labels come later, by hindsight labelling)."""

ROBOT_TYPE = "playroom"
_PUBLISHED_PARTS = ("meta", "data", "videos")
# Shards LeRobot never rewrites once their writer is closed (hard-linked into snapshots).
_IMMUTABLE_PREFIXES = ("data", "videos", "meta/episodes")
_TINY_FILE_SIZE_MB = 1e-9  # below any real shard: forces one new file per episode while saving
_embed_lock = threading.Lock()


def play_features(camera_names: tuple[str, ...] = (), image_size: tuple[int, int] = (128, 128)) -> dict:
    """The full feature dict of a written play dataset: the shared schema with its provenance columns and the
    block rotation, the ``producer`` feature stamped with the predicate version
    (:func:`provenance.stamp_features`)."""
    return P.stamp_features(
        F.dataset_features(camera_names, image_size, provenance=True, block_rotation=True)
    )


@contextlib.contextmanager
def sealed_save(dataset, use_arrow_columns: bool = True) -> Iterator[None]:
    """Scope narrow overrides of LeRobot internals around one ``save_episode`` call of ``dataset`` (a
    ``LeRobotDataset`` being written), as :meth:`PlayDatasetWriter.save_episode` does.

    - ``embed_images`` (a per-frame ``datasets.map`` that costs ~1 s per 1800 frames) is skipped when the
      dataset has no ``image``-dtype feature: it only embeds image bytes, and ``video`` features are not
      stored in parquet, so for our datasets it is an identity. Swapped under a lock, restored after.
    - The data/video file-size limits are lowered in memory so the episode opens new files (closed
      shards are then immutable and can be hard-linked); ``info.json`` is rewritten with the real limits.
    - ``meta.get_task_index`` (a pandas lookup that ``save_episode`` makes once per *frame*, ~0.1 ms each)
      remembers the indices it found during the call: the task table does not change between those
      lookups (new tasks are registered before them), so the answers are the same.
    - The episode's plain columns reach ``datasets.Dataset.from_dict`` as Arrow arrays, which skips its
      per-row Python encoding and builds the same table (:mod:`lerobot_play.datasets.arrow_columns`);
      off with ``use_arrow_columns=False`` (LeRobot's own encoding, e.g. to measure the difference).
    """
    from lerobot.datasets import dataset_writer
    from lerobot.datasets.io_utils import write_info

    info = dataset.meta.info
    limits = (info.data_files_size_in_mb, info.video_files_size_in_mb)
    has_images = any(ft["dtype"] == "image" for ft in dataset.meta.features.values())
    with _embed_lock:
        original_embed = dataset_writer.embed_images
        if not has_images:
            dataset_writer.embed_images = lambda ds: ds
        info.data_files_size_in_mb = info.video_files_size_in_mb = _TINY_FILE_SIZE_MB
        dataset.meta.get_task_index = _remembering(dataset.meta.get_task_index)  # instance attribute
        try:
            with arrow_columns(dataset_writer) if use_arrow_columns else contextlib.nullcontext():
                yield
        finally:
            del dataset.meta.get_task_index  # back to the class's method
            dataset_writer.embed_images = original_embed
            info.data_files_size_in_mb, info.video_files_size_in_mb = limits
    write_info(info, dataset.meta.root)


def _remembering(lookup):
    """``lookup`` that remembers the indices it found (not the misses: a task may be added after one)."""
    found: dict = {}

    def get(task):
        index = found.get(task)
        if index is None:
            index = found[task] = lookup(task)
            if index is None:
                del found[task]
        return index

    return get


class PlayDatasetWriter:
    """Write play episodes to a LeRobotDataset at ``root``, committing each one atomically.

    Args:
        root: the dataset directory (``--dataset.root`` of stock tools).
        repo_id: LeRobot repo id label (only a name when ``root`` is given).
        source: default ``source`` of the episodes (one of ``features.SOURCES``).
        producer: who makes the data, stored per frame (e.g. ``"play_operator/v1"`` or a checkpoint path).
        camera_names: cameras stored as ``observation.images.<name>`` videos; none by default.
        image_size: (height, width) of the camera images.
        resume: if ``root`` already holds a dataset, append to it (True) or refuse (False).
        fps: frame rate; must equal ``features.FPS`` unless you know why.
        provenance: what the run adds to its entry in ``meta/provenance.json`` (e.g. ``{"seed": 0}``); the
            writer fills in the command line, the versions, the producer and the episode range.
        behaviour: the ``behaviour`` of frames added without one (default: ``source``, e.g. ``cloned``);
            their ``attempt_index`` is ``features.NO_ATTEMPT``.
        use_arrow_columns: build each episode's table from Arrow columns (default); False: LeRobot's own
            per-row encoding, the same files more slowly (:func:`sealed_save`).

    Raises:
        FileExistsError: ``root`` exists and ``resume`` is False, or ``root`` is not a dataset.
        ValueError: bad arguments, or resuming a dataset whose features differ (one written without
            ``observation.block_rotation`` included: it is refused, not extended).
        DamagedDatasetError: resuming a dataset with an unreadable file or counts that disagree
            (:mod:`lerobot_play.datasets.verify`; a ``ValueError``).
        RuntimeError: another writer holds ``root``.
    """

    def __init__(
        self,
        root: str | Path,
        repo_id: str = "local/play",
        *,
        source: str = "human",
        producer: str = "unknown",
        camera_names: tuple[str, ...] = (),
        image_size: tuple[int, int] = (128, 128),
        resume: bool = False,
        fps: int = F.FPS,
        provenance: dict | None = None,
        behaviour: str | None = None,
        use_arrow_columns: bool = True,
    ) -> None:
        if source not in F.SOURCES:
            raise ValueError(f"source={source!r} is not one of {F.SOURCES}")
        self.behaviour = _behaviour(source if behaviour is None else behaviour)
        self.root = Path(root).resolve()
        self.repo_id = repo_id
        self.source = source
        self.producer = producer
        self.fps = fps
        self.use_arrow_columns = use_arrow_columns
        self.features = play_features(tuple(camera_names), image_size)
        self.camera_names = tuple(camera_names)
        # Frames without images are buffered here and handed to LeRobot once per episode: the same
        # dataset bits (tests/datasets/test_writer_fast_path.py) at a fraction of the per-frame cost.
        self._buffered = not self.camera_names
        self._live = self.root.with_name(f".{self.root.name}.live")
        self._next = self.root.with_name(f".{self.root.name}.next")
        self._lock_path = self.root.with_name(f".{self.root.name}.lock")
        self._lock_fd: int | None = self._acquire_lock()
        self._episode: dict | None = None
        self._dataset: LeRobotDataset | None = None
        self._published = (0, 0)
        self._run = {
            "command": P.command_line(),
            **P.environment_record(),
            "producer": producer,
            "source": source,
            **(provenance or {}),
        }
        self._runs: list[dict] = []
        try:
            self._open(resume)
        except BaseException:
            self._release_lock()
            raise

    # ------------------------------------------------------------------ opening
    def _acquire_lock(self) -> int:
        self.root.parent.mkdir(parents=True, exist_ok=True)
        try:
            return acquire_lock(self._lock_path)
        except RuntimeError:
            raise RuntimeError(f"another writer is recording into {self.root}") from None

    def _release_lock(self) -> None:
        if self._lock_fd is not None:
            release_lock(self._lock_fd, self._lock_path)
            self._lock_fd = None

    def _open(self, resume: bool) -> None:
        recover_interrupted_swap(self.root)
        for stale in (self._live, self._next):
            clear_leftover(stale)  # an interrupted run's (we hold the lock, so no writer uses them)
        if self.root.exists():
            if not (self.root / "meta" / "info.json").is_file():
                if any(self.root.iterdir()):
                    raise FileExistsError(f"root={self.root} exists and is not a LeRobot dataset; refusing")
                self.root.rmdir()
            elif not resume:
                raise FileExistsError(
                    f"root={self.root} already holds a dataset; pass resume=True (--resume=true) to append "
                    "to it, or choose a new directory. Nothing was changed."
                )
            else:
                verify_for_append(self.root)  # a damaged dataset is refused before anything is written
                self._refuse_incompatible()  # and one of other versions, or without a derived feature
                self._resume_live()
                meta = self._live_dataset().meta
                self._published = (meta.total_episodes, meta.total_frames)
                self._runs = P.read_runs(self.root)
                self._start_run()
                return
        self._create_live()
        self._start_run()

    def _refuse_incompatible(self) -> None:
        features = json.loads((self.root / "meta" / "info.json").read_text())["features"]
        refusal = P.resume_refusal(self.root, features)
        if refusal is not None:
            raise ValueError(refusal)
        missing = [key for key in F.DERIVED_FEATURES if key in self.features and key not in features]
        if missing:  # before the live copy is made: nothing beside root is left behind either
            raise ValueError(
                f"cannot resume {self.root}: it has no {', '.join(missing)} feature (written before "
                "lerobot-play wrote it), so appended episodes could not carry it; nothing was changed. "
                "Record into a new directory"
            )

    def _start_run(self) -> None:
        self._run.update(first_episode=self._published[0], episodes=0)
        self._runs.append(self._run)

    def _create_live(self) -> None:
        from lerobot.datasets import LeRobotDataset

        self._dataset = LeRobotDataset.create(
            self.repo_id,
            self.fps,
            self.features,
            root=self._live,
            robot_type=ROBOT_TYPE,
            use_videos=bool(self.camera_names),
            video_backend="pyav",
            image_writer_threads=4 if self.camera_names else 0,
        )
        mark_owned(self._live)

    def _resume_live(self) -> None:
        from lerobot.datasets import LeRobotDataset

        snapshot_tree(self.root, self._live, _PUBLISHED_PARTS, _IMMUTABLE_PREFIXES)  # marked as ours
        dataset = LeRobotDataset.resume(
            self.repo_id,
            root=self._live,
            video_backend="pyav",
            image_writer_threads=4 if self.camera_names else 0,
        )
        self._dataset = dataset
        self._check_features(dataset.meta.features, dataset.meta.fps)

    def _check_features(self, stored: dict, fps: int) -> None:
        if fps != self.fps:
            raise ValueError(f"cannot resume {self.root}: it was recorded at fps={fps}, expected {self.fps}")
        for key, ft in self.features.items():
            old = stored.get(key)
            if old is None or old["dtype"] != ft["dtype"] or tuple(old["shape"]) != tuple(ft["shape"]):
                raise ValueError(
                    f"cannot resume {self.root}: feature {key!r} is {old and (old['dtype'], old['shape'])}, "
                    f"expected {(ft['dtype'], ft['shape'])}"
                )
        extra = set(stored) - set(self.features) - {"timestamp", "frame_index", "episode_index", "index"}
        if extra - {"task_index"}:
            raise ValueError(f"cannot resume {self.root}: it has extra features {sorted(extra)}")

    # ------------------------------------------------------------------ writing
    @property
    def num_episodes(self) -> int:
        """Episodes published at ``root`` so far (including those of a resumed dataset)."""
        return self._published[0]

    @property
    def num_frames(self) -> int:
        """Frames published at ``root`` so far."""
        return self._published[1]

    @property
    def pending_frames(self) -> int:
        """Frames added to the current, not yet committed episode."""
        return 0 if self._episode is None else self._episode["frames"]

    def start_episode(self, seed: int, source: str | None = None) -> None:
        """Begin a new episode; frames added until :meth:`save_episode` belong to it.

        Args:
            seed: the producer's seed for this episode (stored per frame as ``episode_seed``).
            source: overrides the writer's default ``source`` for this episode.
        """
        source = self.source if source is None else source
        if source not in F.SOURCES:
            raise ValueError(f"source={source!r} is not one of {F.SOURCES}")
        if self.pending_frames:
            raise RuntimeError("start_episode() called with unsaved frames; save or discard them first")
        self._episode = {
            "seed": np.array([int(seed)], dtype=np.int64),
            "source": source,
            "frames": 0,
            "rows": _FrameRows() if self._buffered else None,
            "behaviours": [],
            "attempts": [],
        }

    def add_frame(
        self,
        state: np.ndarray,
        environment_state: np.ndarray,
        action: np.ndarray,
        images: dict[str, np.ndarray] | None = None,
        *,
        behaviour: str | None = None,
        attempt_index: int | None = None,
    ) -> None:
        """Append one 30 Hz frame (the observation and the action taken from it) to the episode.

        ``behaviour`` and ``attempt_index`` (the producer's behaviour at this frame and its index in the run)
        default to the writer's ``behaviour`` and ``features.NO_ATTEMPT``.

        Raises:
            ValueError: a vector of the wrong size or with NaN/inf, or the wrong cameras (naming the field).
        """
        episode = self._episode
        if episode is None:
            raise RuntimeError("add_frame() before start_episode()")
        images = images or {}
        if (images or self.camera_names) and set(images) != set(self.camera_names):  # no sets without cameras
            raise ValueError(f"images has cameras {sorted(images)}, expected {sorted(self.camera_names)}")
        behaviour = self.behaviour if behaviour is None else _behaviour(behaviour)
        attempt = np.array([F.NO_ATTEMPT if attempt_index is None else int(attempt_index)], dtype=np.int64)
        if not self._buffered:  # LeRobot's per-frame path (its image writer needs it for cameras)
            env_state = _vector(environment_state, F.ENV_DIM, "environment_state")
            frame = {
                F.OBS_STATE: _vector(state, F.STATE_DIM, "state"),
                F.OBS_ENV_STATE: env_state,
                F.OBS_BLOCK_ROTATION: block_rotation_feature(env_state),
                F.ACTION: _vector(action, F.ACTION_DIM, "action"),
                F.SOURCE_KEY: episode["source"],
                EPISODE_SEED_KEY: episode["seed"],
                PRODUCER_KEY: self.producer,
                BEHAVIOUR_KEY: behaviour,
                ATTEMPT_INDEX_KEY: attempt,
                "task": PLAY_TASK,
            }
            for cam, img in images.items():
                frame[F.OBS_IMAGES_PREFIX + cam] = img
            self._live_dataset().add_frame(frame)
        else:
            episode["rows"].append(state, environment_state, action)
            episode["behaviours"].append(behaviour)
            episode["attempts"].append(attempt)
        episode["frames"] += 1

    def discard_episode(self) -> None:
        """Drop the frames of the current episode (nothing on disk changes)."""
        if self._dataset is not None and self._dataset.has_pending_frames():
            self._dataset.clear_episode_buffer()
        self._episode = None

    def save_episode(self) -> int:
        """Commit the current episode: after this returns, ``root`` holds it (atomically published).

        Returns:
            The number of committed episodes.
        """
        episode = self._episode
        if episode is None or not episode["frames"]:  # no pending_frames
            raise RuntimeError("save_episode() with no frames; call start_episode() and add_frame() first")
        dataset = self._live_dataset()
        with _deferred_sigint():  # Ctrl-C during a commit takes effect right after it
            with sealed_save(dataset, self.use_arrow_columns):
                rows = episode["rows"]
                dataset.save_episode(None if rows is None else self._episode_data(episode, rows))
            dataset.writer.close_writer()  # data shard footer
            dataset.meta._close_writer()  # episodes-metadata shard footer (no public API for it)
            self._episode = None
            self._publish()
        return self.num_episodes

    def _episode_data(self, episode: dict, rows: _FrameRows) -> dict:
        """The ``episode`` as LeRobot's per-frame ``add_frame`` would have buffered it (same values, same
        types: ``save_episode`` stacks each column), built once from its frame ``rows``."""
        n, meta = rows.n, self._live_dataset().meta
        # the keys in the order of LeRobot's own buffer
        data: dict = {"size": n, "task": [PLAY_TASK] * n, **{key: [] for key in meta.features}}
        data.update(
            {
                "episode_index": meta.total_episodes,
                "frame_index": list(range(n)),
                "timestamp": [i / meta.fps for i in range(n)],
                F.OBS_STATE: rows.block(0, F.STATE_DIM),
                F.OBS_ENV_STATE: rows.block(F.STATE_DIM, F.ENV_DIM),
                F.ACTION: rows.block(F.STATE_DIM + F.ENV_DIM, F.ACTION_DIM),
                F.OBS_BLOCK_ROTATION: rows.block(_ROTATION_START, F.BLOCK_ROTATION_DIM),
                F.SOURCE_KEY: [episode["source"]] * n,
                EPISODE_SEED_KEY: [episode["seed"]] * n,
                PRODUCER_KEY: [self.producer] * n,
                BEHAVIOUR_KEY: episode["behaviours"],
                ATTEMPT_INDEX_KEY: episode["attempts"],
            }
        )
        return data

    def _publish(self) -> None:
        meta = self._live_dataset().meta
        self._run["episodes"] = meta.total_episodes - self._run["first_episode"]
        P.write_runs(self._live, self._runs)
        snapshot_tree(self._live, self._next, _PUBLISHED_PARTS, _IMMUTABLE_PREFIXES)  # marked as ours
        swap_into_place(self._next, self.root)
        self._published = (meta.total_episodes, meta.total_frames)

    def _live_dataset(self) -> LeRobotDataset:
        """The open live dataset (None before opening and after :meth:`close`)."""
        if self._dataset is None:
            raise RuntimeError(f"the writer of {self.root} is not open (closed, or failed to open)")
        return self._dataset

    def close(self) -> None:
        """Discard an unfinished episode, release the live copy and the lock. ``root`` stays as committed."""
        if self._dataset is not None:
            with contextlib.suppress(Exception):
                self.discard_episode()
                self._dataset.finalize()
            self._dataset = None
            for work in (self._live, self._next):  # .next: an interrupted publish
                with contextlib.suppress(OSError):  # marker removed last: a kill here leaves it marked
                    clear_leftover(work)
        self._release_lock()

    def __enter__(self) -> PlayDatasetWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


@contextlib.contextmanager
def _deferred_sigint() -> Iterator[None]:
    """Hold back SIGINT (Ctrl-C) for the duration of the block, then deliver it (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: received.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received and callable(previous):
        previous(signal.SIGINT, None)


_STATE_SHAPE, _ENV_SHAPE, _ACTION_SHAPE = (F.STATE_DIM,), (F.ENV_DIM,), (F.ACTION_DIM,)
_ACTION_START = F.STATE_DIM + F.ENV_DIM
_ROTATION_START = _ACTION_START + F.ACTION_DIM
_sum = np.add.reduce
"""``ndarray.sum`` without its Python wrapper (the same reduction)."""


class _FrameRows:
    """The float32 frames of one episode (state | environment_state | action | block rotation per row), in
    a growing buffer: one row copy and one finiteness check per frame instead of LeRobot's per-frame dict
    path; the block rotation is computed from the row's stored angles."""

    _DIMS = (("state", F.STATE_DIM), ("environment_state", F.ENV_DIM), ("action", F.ACTION_DIM))
    _WIDTH = _ROTATION_START + F.BLOCK_ROTATION_DIM

    def __init__(self, capacity: int = 2048) -> None:
        self._buf = np.empty((capacity, self._WIDTH), dtype=np.float32)
        self.n = 0

    def append(self, state, environment_state, action) -> None:
        if self.n == len(self._buf):
            self._buf = np.concatenate([self._buf, np.empty_like(self._buf)])
        row = self._buf[self.n]
        if (
            getattr(state, "shape", None) == _STATE_SHAPE
            and getattr(environment_state, "shape", None) == _ENV_SHAPE
            and getattr(action, "shape", None) == _ACTION_SHAPE
        ):  # the same float32 casts as np.asarray(value, np.float32)
            row[: F.STATE_DIM] = state
            row[F.STATE_DIM : _ACTION_START] = environment_state
            row[_ACTION_START:_ROTATION_START] = action
        else:
            start = 0
            for value, (field, dim) in zip((state, environment_state, action), self._DIMS, strict=True):
                row[start : start + dim] = _vector(value, dim, field)
                start += dim
        # float64 sum of float32 values cannot overflow: it is finite iff every entry is
        if not math.isfinite(_sum(row[:_ROTATION_START], dtype=np.float64)):
            start = 0
            for field, dim in self._DIMS:
                _vector(row[start : start + dim], dim, field)  # raises naming the field
                start += dim
        row[_ROTATION_START:] = block_rotation_feature(row[F.STATE_DIM : _ACTION_START])
        self.n += 1

    def block(self, start: int, dim: int) -> np.ndarray:
        """Columns ``start:start+dim`` of the frames so far, (n, dim) float32."""
        return self._buf[: self.n, start : start + dim]


def _behaviour(value) -> str:
    if not isinstance(value, str) or not value:
        raise ValueError(f"behaviour={value!r}: expected a non-empty string")
    return value


def _vector(value, dim: int, field: str) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float32).reshape(-1)
    if arr.shape != (dim,):
        raise ValueError(f"{field} has shape {np.shape(value)}, expected ({dim},)")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{field} contains NaN or inf: {arr}")
    return arr
