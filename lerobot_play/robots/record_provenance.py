"""Provenance for the datasets stock ``lerobot-record`` writes with ``--robot.type=playroom_sim``.

LeRobot 0.7.1 gives a ``Robot`` no handle on the dataset it records into, and a robot's features are
names and shapes only (no ``info``). But ``lerobot-record``'s ``record()`` creates (or resumes) the
``LeRobotDataset`` first and then calls ``robot.connect()``, and it calls ``dataset.finalize()`` before
``robot.disconnect()``. So :func:`attach`, called by :meth:`PlayroomSim.connect`, takes the ``dataset``
and ``cfg`` locals of that ``record()`` call from the call stack (the one place the robot can learn the
root; a robot used outside ``lerobot-record`` finds none and stamps nothing), and:

- on a new dataset, stamps the predicate and observation-convention versions into ``meta/info.json`` ->
  ``features.observation.state.info`` (the in-memory info LeRobot rewrites at every ``save_episode``, and
  the file at once), the same keys the play writer puts in ``features.producer.info``;
- on ``--resume=true``, refuses a dataset stamped with other versions, in one line, before the sim starts
  or anything is written (:func:`lerobot_play.datasets.provenance.resume_refusal`);
- on ``--resume=true``, refuses a dataset whose ``observation.state`` has other names than the robot's
  observation (one recorded before the robot recorded the block rotation), in one line, when the robot is
  made: before LeRobot's own feature check prints both feature dicts (:func:`refuse_other_observations`);
- appends this run to ``meta/provenance.json``: the command line, the lerobot-play version and commit,
  the MuJoCo version, the numerics mode, the versions, the robot's scene seed and the teleoperator's
  type and seed, and its first episode; ``disconnect`` fills in its episode count (a run killed before
  that gets it from the next run, or keeps ``null``).

Not stamped: the per-episode reset seed (stock recording has no ``episode_seed`` column, and the robot's
scene resets, from ``robot.seed`` in sequence, need not fall on episode boundaries) and the per-frame
``source`` / ``producer`` / ``behaviour`` columns of ``lerobot-play record``.
"""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path
from types import FrameType
from typing import Any

from lerobot_play.config_checks import config_check
from lerobot_play.datasets import provenance as P

logger = logging.getLogger(__name__)

_RECORD_MODULE = "lerobot.scripts.lerobot_record"
_STAMPED_FEATURE = "observation.state"


def _record_locals() -> dict[str, Any] | None:
    """The locals of the stock ``lerobot-record`` ``record()`` call up the stack, or None."""
    frame: FrameType | None = sys._getframe(1)
    while frame is not None:
        if frame.f_code.co_name == "record" and frame.f_globals.get("__name__") == _RECORD_MODULE:
            return frame.f_locals
        frame = frame.f_back
    return None


def _find_record_call() -> tuple[Any, Any] | None:
    """``(dataset, cfg)`` of the stock ``lerobot-record`` ``record()`` call up the stack, or None."""
    found = _record_locals()
    if found is None or found.get("dataset") is None:
        return None
    return found["dataset"], found.get("cfg")


@config_check
def refuse_other_observations(names: tuple[str, ...]) -> None:
    """Under ``lerobot-record --resume=true``, refuse a dataset whose ``observation.state`` names differ
    from ``names`` (the robot's scalar observations, in order); nothing else is checked here.

    Raises:
        ValueError: (``SystemExit`` with one line under the stock CLIs) naming the dataset, what its
            ``observation.state`` holds and what the robot records.
    """
    found = _record_locals()
    cfg = None if found is None else found.get("cfg")
    if cfg is None or not getattr(cfg, "resume", False):
        return
    from lerobot.utils.constants import HF_LEROBOT_HOME

    from lerobot_play.datasets.features import BLOCK_ROTATION_NAMES, FULL_STATE_NAMES

    root = Path(cfg.dataset.root) if cfg.dataset.root else HF_LEROBOT_HOME / cfg.dataset.repo_id
    try:
        stored = json.loads((root / "meta" / "info.json").read_text())["features"][_STAMPED_FEATURE]["names"]
    except (OSError, ValueError, KeyError, TypeError):
        return  # no such dataset, or not this robot's: LeRobot's resume says what is wrong
    if list(stored) == list(names):
        return
    if list(stored) == list(FULL_STATE_NAMES):
        why = (
            f"its {_STAMPED_FEATURE} has the {len(stored)} dims of the 19-D state only (recorded before "
            f"playroom_sim recorded the block rotation, {BLOCK_ROTATION_NAMES[0]} ... {BLOCK_ROTATION_NAMES[-1]})"
        )
    else:
        why = f"its {_STAMPED_FEATURE} names {list(stored)} differ from playroom_sim's"
    raise ValueError(
        f"cannot resume {root}: {why}; playroom_sim records the {len(names)} dims {names[0]} ... "
        f"{names[-1]}; nothing was changed. Record into a new --dataset.root"
    )


@config_check
def _check_resumable(root: Path, features: dict) -> None:
    refusal = P.resume_refusal(root, features)
    if refusal is not None:
        raise ValueError(refusal)


def _teleop_record(cfg: Any) -> dict:
    teleop = getattr(cfg, "teleop", None)
    if teleop is None:
        return {"operator": None, "producer": None}
    kind = getattr(teleop, "type", type(teleop).__name__)
    if kind == "play_operator":
        from lerobot_play.operators.play_operator import PRODUCER

        return {"operator": kind, "producer": PRODUCER, "operator_seed": teleop.seed}
    return {"operator": kind, "producer": kind}


class RecordProvenance:
    """This run's entry in the run log of a stock ``lerobot-record`` dataset; see the module doc."""

    def __init__(self, dataset: Any, run: dict) -> None:
        self.dataset = dataset
        self.root = Path(dataset.root)
        self.run = run
        self._write(open_runs_end=run["first_episode"])

    def _write(self, open_runs_end: int | None = None) -> None:
        runs = P.read_runs(self.root)
        if open_runs_end is not None:  # a killed run's count: up to where this one starts
            for old in runs:
                if old.get("episodes") is None:
                    old["episodes"] = open_runs_end - old["first_episode"]
            runs.append(self.run)
        else:
            runs[-1] = self.run
        P.write_runs(self.root, runs)

    def close(self) -> None:
        """Write this run's episode count (``lerobot-record`` has finalized the dataset by now)."""
        self.run["episodes"] = self.dataset.meta.total_episodes - self.run["first_episode"]
        self._write()


def attach(robot_config: Any) -> RecordProvenance | None:
    """Stamp the dataset ``lerobot-record`` is recording into and log this run; None outside it.

    Raises:
        ValueError: (``SystemExit`` with one line under the stock CLIs) resuming a dataset recorded
            under other predicate or observation-convention versions.
    """
    found = _find_record_call()
    if found is None:
        logger.debug("playroom_sim: not connected by lerobot-record; no dataset to stamp")
        return None
    dataset, cfg = found
    from lerobot.datasets.io_utils import write_info

    root = Path(dataset.root)
    meta = dataset.meta
    features = meta.info.features
    first = meta.total_episodes
    if first > 0:
        _check_resumable(root, features)
    stamped = P.stored_predicate_version({"features": features}) is not None
    if not stamped and first == 0 and _STAMPED_FEATURE in features:
        info = dict(features[_STAMPED_FEATURE].get("info") or {})
        features[_STAMPED_FEATURE]["info"] = {**info, **P.current_stamp()}
        write_info(meta.info, root)
    elif not stamped:
        logger.warning(
            "%s: its %d episodes carry no version stamp (recorded before lerobot-play stamped stock "
            "recordings), so meta/info.json stays unstamped; this run is logged in %s",
            root,
            first,
            P.RUNS_FILE,
        )
    run = {
        "command": P.command_line(),
        **P.environment_record(),
        "recorder": "lerobot-record",
        "robot": "playroom_sim",
        "seed": robot_config.seed,
        **_teleop_record(cfg),
        "source": "human",
        "first_episode": first,
        "episodes": None,
    }
    return RecordProvenance(dataset, run)
