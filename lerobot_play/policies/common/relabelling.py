"""Which frame each training frame's goal is (``goal_relabelling``), and where training windows may start.

- ``"window_end"`` (the paper's hindsight relabelling): no table of goals; a window's goal is its last real
  step (:mod:`.goals`).
- ``"attempts"``: the success state of the frame's task attempt (:mod:`.attempt_goals`); windows start only
  at frames that have one (the sampler's other frames are redrawn among them). Data with no attempts at all
  (cloned or random play) falls back to ``"window_end"``.
- ``"attempts_or_window_end"``: attempt goals where a window starts inside a successful attempt, the window-end
  goal everywhere else (no redraw): every frame trains, so data without attempts (cloned, random play) counts
  as much as in the paper's relabelling.
"""

from __future__ import annotations

import logging
from typing import Any

import numpy as np
import torch
from torch import Tensor

from lerobot_play.policies.common.attempt_goals import attempt_goal_rows, read_attempt_columns
from lerobot_play.policies.common.windows import FrameTable

logger = logging.getLogger(__name__)

GOAL_RELABELLINGS = ("attempts", "attempts_or_window_end", "window_end")
"""Policy field ``goal_relabelling``."""


def relabelled_goal_rows(
    relabelling: str, meta: Any, table: FrameTable, state_keys, max_ahead: int
) -> Tensor | None:
    """(N,) table row of each frame's goal (-1: none) for ``relabelling``, from the raw ``table``; None when
    ``"attempts"`` finds no successful task attempt in the data (no ``behaviour``/``attempt_index`` columns:
    cloned or random play, teleoperation), which is then relabelled at the window end (logged)."""
    states = torch.cat([table.columns[key] for key in state_keys], dim=-1).double().numpy()
    frames = torch.arange(table.num_frames)
    episode_start = (table.previous_rows(frames) == frames).numpy()
    if relabelling in ("attempts", "attempts_or_window_end"):
        columns = read_attempt_columns(meta, table.first_index, table.num_frames)
        goal = np.full(table.num_frames, -1, dtype=np.int64)
        if columns is not None:
            goal = attempt_goal_rows(states, *columns, episode_start, max_ahead)
        if not (goal >= 0).any():
            logger.warning(
                "goal_relabelling='attempts': the dataset at %s has no successful task attempt (no "
                "'behaviour'/'attempt_index' columns, or no attempt reached its task); its windows are "
                "relabelled at their last step (goal_relabelling='window_end')",
                meta.root,
            )
            return None
    else:
        raise ValueError(f"goal_relabelling must be one of {GOAL_RELABELLINGS}, got {relabelling!r}")
    has = goal >= 0
    ahead = (goal - frames.numpy())[has]
    logger.info(
        "%s goals for %.1f %% of %d frames, median %d steps ahead",
        relabelling,
        100.0 * float(has.mean()),
        table.num_frames,
        int(np.median(ahead)) if len(ahead) else 0,
    )
    return torch.from_numpy(goal)


def redraw_starts(
    index: Tensor, goal_rows: Tensor, starts: Tensor, first_index: int, generator: torch.Generator | None
) -> tuple[Tensor, Tensor]:
    """Window starts (B,) with every frame that has no goal replaced by a random frame that has one.

    Args:
        index: (B,) absolute frame indices from the sampler.
        goal_rows: (N,) table row of each frame's goal (-1: none).
        starts: (M,) table rows that have a goal.
        first_index: absolute index of table row 0.

    Returns:
        The new (B,) absolute indices and the (B,) bool mask of the sampler's frames that were kept.
    """
    rows = index.to(goal_rows.device, torch.long) - first_index
    kept = goal_rows[rows] >= 0
    missing = int((~kept).sum())
    if missing:
        pick = torch.randint(len(starts), (missing,), generator=generator, device="cpu").to(starts.device)
        rows = rows.clone()
        rows[~kept] = starts[pick]
    return rows + first_index, kept
