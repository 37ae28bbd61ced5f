"""Fast training windows: a dataset's state/action columns held in RAM, gathered by absolute frame index.

LeRobot's per-frame window queries (``observation_delta_indices``) cost ~20 ms per 64-step sample on this
hardware. Instead the policies ask stock ``lerobot-train`` for single frames (no delta indices), read
the absolute ``index`` of each sampled frame from the batch, and cut the window that starts there out of
a :class:`FrameTable`: every needed column of the dataset, loaded once through Arrow (milliseconds for
100 k frames) and normalized once with the stock LeRobot normalizer.

Windows never cross an episode boundary: each frame knows the end of its own episode. Because the
sampler (``EpisodeAwareSampler``) only proposes frames of the selected episodes
(``--dataset.episodes=[...]``), windows stay inside the selection too.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import torch
from torch import Tensor

INDEX_KEY = "index"
"""Batch/dataset column with the absolute frame index (added by LeRobotDataset)."""

EPISODE_INDEX_KEY = "episode_index"
"""Batch/dataset column with the episode of a frame."""

PAD_MASK_KEY = "action_is_pad"
"""LeRobot's name for the (B, T) bool mask that marks padded window slots (True = padding)."""


def _column_to_numpy(column: pa.ChunkedArray, key: str, width: int) -> np.ndarray:
    """A list-typed Arrow column of ``width`` floats per row as an (N, width) float32 array."""
    flat = column.combine_chunks()
    if (
        pa.types.is_list(flat.type)
        or pa.types.is_fixed_size_list(flat.type)
        or pa.types.is_large_list(flat.type)
    ):
        values = flat.flatten().to_numpy(zero_copy_only=False)
    else:  # a scalar column stored unwrapped
        values = flat.to_numpy(zero_copy_only=False)
    if values.size != len(flat) * width:
        raise ValueError(
            f"dataset column {key!r} holds {values.size} values for {len(flat)} frames; expected {width} per frame"
        )
    return values.astype(np.float32, copy=False).reshape(len(flat), width)


def _data_files(root: Path, data_path: str, episodes: Mapping[str, Sequence[int]]) -> list[Path]:
    pairs = sorted(set(zip(episodes["data/chunk_index"], episodes["data/file_index"], strict=True)))
    return [root / data_path.format(chunk_index=c, file_index=f) for c, f in pairs]


@dataclass
class WindowBatch:
    """A batch of windows gathered from a :class:`FrameTable`.

    Attributes:
        values: key -> (B, T, D) window values; padded slots repeat the window's last real frame.
        is_pad: (B, T) bool, True where a slot lies past the window's length (never train on these).
        lengths: (B,) int64 number of real steps of each window (>= 1).
        last: key -> (B, D) value at the last real step of each window (e.g. a hindsight goal).
        previous: key -> (B, D) value of the frame before each window's first step in its episode; the
            first step's own value where the window starts its episode.
        goal: key -> (B, D) value at each window's goal: its relabelled goal row where its first frame has
            one (``goal_rows`` of :meth:`FrameTable.windows`), else ``last``.
    """

    values: dict[str, Tensor]
    is_pad: Tensor
    lengths: Tensor
    last: dict[str, Tensor]
    previous: dict[str, Tensor]
    goal: dict[str, Tensor]


class FrameTable:
    """Columns of a LeRobot dataset in RAM, indexed by absolute frame ``index``.

    Args:
        columns: key -> (N, D) float32 tensors, row ``r`` holding frame ``first_index + r``.
        episode_end: (N,) int64 absolute index one past the last frame of each row's episode.
        first_index: absolute index of row 0.
    """

    def __init__(self, columns: dict[str, Tensor], episode_end: Tensor, first_index: int = 0) -> None:
        n = episode_end.shape[0]
        for key, col in columns.items():
            if col.dim() != 2 or col.shape[0] != n:
                raise ValueError(f"column {key!r} has shape {tuple(col.shape)}; expected ({n}, D)")
        self.columns = columns
        self.episode_end = episode_end
        self.first_index = first_index

    @property
    def num_frames(self) -> int:
        """Number of frames held."""
        return int(self.episode_end.shape[0])

    @classmethod
    def from_dataset_meta(cls, meta, widths: Mapping[str, int]) -> FrameTable:
        """Read ``widths`` columns (key -> values per frame) of every episode of a local LeRobot dataset.

        Args:
            meta: a ``LeRobotDatasetMetadata`` with ``root``, ``data_path``, ``episodes`` and ``features``.
            widths: key -> expected number of float values per frame.

        Raises:
            ValueError: naming the key, when a needed column is missing or has another width.
        """
        for key, width in widths.items():
            feature = meta.features.get(key)
            if feature is None:
                raise ValueError(
                    f"dataset at {meta.root} has no feature {key!r}; expected one of shape ({width},) "
                    f"(it has {sorted(meta.features)})"
                )
            if int(np.prod(feature["shape"])) != width:
                raise ValueError(
                    f"dataset feature {key!r} has shape {tuple(feature['shape'])}; expected ({width},)"
                )
        names = [INDEX_KEY, EPISODE_INDEX_KEY, *widths]
        files = _data_files(Path(meta.root), meta.data_path, meta.episodes)
        table = pa.concat_tables([pq.read_table(path, columns=names) for path in files])
        index = table.column(INDEX_KEY).to_numpy()
        order = np.argsort(index, kind="stable")
        index = index[order]
        first = int(index[0])
        if not np.array_equal(index, np.arange(first, first + len(index))):
            raise ValueError(f"dataset at {meta.root}: frame indices are not contiguous from {first}")
        episode = table.column(EPISODE_INDEX_KEY).to_numpy()[order]
        columns = {
            key: torch.from_numpy(_column_to_numpy(table.column(key), key, w)[order].copy())
            for key, w in widths.items()
        }
        return cls(columns, torch.from_numpy(_episode_end(episode, first)), first)

    def map_columns(self, fn) -> None:
        """Replace every column with ``fn(key, column)`` (e.g. normalize once, move to a device)."""
        self.columns = {key: fn(key, col) for key, col in self.columns.items()}
        self.episode_end = self.episode_end.to(next(iter(self.columns.values())).device)

    def frames(self, index: Tensor) -> dict[str, Tensor]:
        """key -> (B, D) values of the frames with absolute indices ``index`` (B,)."""
        return self._take(self._rows(index))

    def _rows(self, index: Tensor) -> Tensor:
        rows = index.to(self.episode_end.device, torch.long) - self.first_index
        if rows.numel() and (int(rows.min()) < 0 or int(rows.max()) >= self.num_frames):
            raise IndexError(
                f"frame index out of range: got [{int(index.min())}, {int(index.max())}], table holds "
                f"[{self.first_index}, {self.first_index + self.num_frames})"
            )
        return rows

    def windows(
        self,
        index: Tensor,
        min_length: int,
        max_length: int,
        generator: torch.Generator | None = None,
        goal_rows: Tensor | None = None,
    ) -> WindowBatch:
        """Windows starting at absolute frames ``index`` (B,), of random length in [min_length, max_length].

        A window is cut short where its episode ends; the batch is padded to its longest window.

        ``goal_rows`` (N,) gives frames a relabelled goal (a table row later in the same episode, or -1 for
        none; :mod:`~lerobot_play.policies.common.relabelling`): a window starting at such a frame is cut at
        its goal row when it would run past it, and ``WindowBatch.goal`` holds that goal; windows starting at
        frames without one have their last real step as their goal.
        """
        if not 1 <= min_length <= max_length:
            raise ValueError(f"need 1 <= min_length <= max_length, got {min_length} and {max_length}")
        rows = self._rows(index)  # (B,)
        device = rows.device
        wanted = torch.randint(min_length, max_length + 1, rows.shape, generator=generator, device="cpu")
        available = self.episode_end[rows] - self.first_index - rows  # (B,) frames left in the episode
        lengths = torch.minimum(wanted.to(device), available)  # (B,)
        relabelled = None if goal_rows is None else goal_rows[rows]  # (B,) -1: no relabelled goal
        if relabelled is not None:
            lengths = torch.where(relabelled >= 0, torch.minimum(lengths, relabelled - rows + 1), lengths)
        steps = torch.arange(int(lengths.max()), device=device)  # (T,)
        is_pad = steps.unsqueeze(0) >= lengths.unsqueeze(1)  # (B, T)
        gather = rows.unsqueeze(1) + torch.minimum(steps.unsqueeze(0), (lengths - 1).unsqueeze(1))  # (B, T)
        last_rows = rows + lengths - 1  # (B,)
        last = self._take(last_rows)  # (B, D)
        goal = last
        if relabelled is not None:
            goal = self._take(torch.where(relabelled >= 0, relabelled, last_rows))  # (B, D)
        return WindowBatch(
            values=self._take(gather),  # (B, T, D)
            is_pad=is_pad,
            lengths=lengths,
            last=last,
            previous=self._take(self.previous_rows(rows)),  # (B, D)
            goal=goal,
        )

    def _take(self, rows: Tensor) -> dict[str, Tensor]:
        """Every column at table rows ``rows`` (any shape): key -> (*rows.shape, D)."""
        return {key: col[rows] for key, col in self.columns.items()}

    def previous_rows(self, rows: Tensor) -> Tensor:
        """Row of the frame before each of ``rows`` (B,) in its episode; the row itself at an episode start."""
        earlier = (rows - 1).clamp_min(0)
        same = (rows > 0) & (self.episode_end[earlier] == self.episode_end[rows])
        return torch.where(same, earlier, rows)

    def within_episode_differences(
        self, keys: Sequence[str], transform: Callable[[Tensor], Tensor] | None = None
    ) -> Tensor:
        """Differences frame - previous frame (N', D) of the concatenated ``keys`` columns (or of ``transform``
        of them, (N, D')), inside episodes."""
        values = torch.cat([self.columns[key] for key in keys], dim=-1)  # (N, D)
        if transform is not None:
            values = transform(values)  # (N, D')
        same_episode = (self.episode_end[1:] == self.episode_end[:-1]).to(values.device)  # (N - 1,)
        return (values[1:] - values[:-1])[same_episode]


def _episode_end(episode: np.ndarray, first_index: int) -> np.ndarray:
    """(N,) absolute index one past the end of each frame's episode, for frames sorted by index."""
    n = len(episode)
    change = np.flatnonzero(np.diff(episode)) + 1  # row where a new episode starts
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [n]])
    return np.repeat(ends + first_index, ends - starts).astype(np.int64)
