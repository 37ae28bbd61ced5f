"""Where a play dataset came from: written into ``meta/`` by the dataset writer, checked by its readers.

Two places, because stock LeRobot keeps one and drops the other:

- ``meta/info.json`` -> ``features.producer.info`` holds :data:`PREDICATE_VERSION_KEY` (the task-predicate
  version the data was recorded under) and :data:`OBS_CONVENTION_VERSION_KEY` (the observation's
  conventions, ``features.OBS_CONVENTION_VERSION``: how the end-effector angles are composed). A stock
  ``lerobot-record`` dataset of the ``playroom_sim`` robot has no ``producer`` feature; the robot stamps
  ``features.observation.state.info`` instead (:mod:`lerobot_play.robots.record_provenance`). LeRobot
  keeps a feature's ``info`` through ``LeRobotDataset.resume``, ``lerobot-edit-dataset`` delete / split /
  merge; its merge refuses to mix datasets whose stamps differ.
- ``meta/provenance.json`` (:data:`RUNS_FILE`) lists every run that wrote episodes: the command line and
  its seed, the lerobot-play version and git commit, the MuJoCo version, the numerics mode, the predicate,
  observation-convention and operator versions, and the episode range. The writer keeps it (and
  ``hub push`` uploads it), as does the ``playroom_sim`` robot under stock ``lerobot-record``; stock edit
  tools leave it out of the datasets they write. It holds no clock time, so the same command gives the
  same file.
"""

from __future__ import annotations

import json
import subprocess
import sys
from functools import cache
from pathlib import Path

PREDICATE_VERSION_KEY = "lerobot_play.predicate_version"
"""Key in ``features.producer.info`` of ``meta/info.json``."""
OBS_CONVENTION_VERSION_KEY = "lerobot_play.obs_convention_version"
"""Key in ``features.producer.info`` of ``meta/info.json`` (``features.OBS_CONVENTION_VERSION``)."""
RUNS_FILE = "meta/provenance.json"
"""The run log, relative to the dataset root."""
_STAMPED_FEATURE = "producer"
_STOCK_STAMPED_FEATURE = "observation.state"
"""Where a stock ``lerobot-record`` dataset of ``playroom_sim`` is stamped (it has no ``producer``)."""


@cache
def _git_commit() -> str | None:
    """The commit of the lerobot-play checkout this process runs, if it runs from a git checkout."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None if out.returncode == 0 else None


def environment_record() -> dict:
    """The versions that decide a recording's bytes and labels, for this process."""
    import mujoco

    import lerobot_play
    from lerobot_play.datasets.features import OBS_CONVENTION_VERSION
    from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION
    from lerobot_play.numerics import portable_env_active

    return {
        "lerobot_play_version": lerobot_play.__version__,
        "git_commit": _git_commit(),
        "mujoco_version": mujoco.__version__,
        "numerics": "portable" if portable_env_active() else "native",
        "predicate_version": PREDICATE_VERSION,
        "obs_convention_version": OBS_CONVENTION_VERSION,
    }


def command_line(argv: list[str] | None = None) -> str:
    """The command as typed (``lerobot-play record --seed=3 ...``), from ``sys.argv`` by default."""
    argv = sys.argv if argv is None else argv
    return " ".join([Path(argv[0]).name, *argv[1:]]) if argv else ""


def stamp_features(features: dict, key: str = _STAMPED_FEATURE) -> dict:
    """``features`` with the current predicate and observation-convention versions in the ``info`` of the
    ``key`` feature (``producer``, or ``observation.state`` for a stock ``lerobot-record`` dataset)."""
    stamped = {name: dict(ft) for name, ft in features.items()}
    if key in stamped:
        info = dict(stamped[key].get("info") or {})
        info.update(current_stamp())
        stamped[key]["info"] = info
    return stamped


def current_stamp() -> dict[str, str]:
    """The stamp this code writes: ``{PREDICATE_VERSION_KEY: ..., OBS_CONVENTION_VERSION_KEY: ...}``."""
    from lerobot_play.datasets.features import OBS_CONVENTION_VERSION
    from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION

    return {PREDICATE_VERSION_KEY: PREDICATE_VERSION, OBS_CONVENTION_VERSION_KEY: OBS_CONVENTION_VERSION}


def _stamp(features: dict) -> tuple[str, dict]:
    """(the stamped feature's key, its stamp) of a features dict; ``(producer, {})`` when unstamped."""
    for key in (_STAMPED_FEATURE, _STOCK_STAMPED_FEATURE):
        info = (features.get(key) or {}).get("info") or {}
        if PREDICATE_VERSION_KEY in info:
            return key, info
    return _STAMPED_FEATURE, {}


def stored_predicate_version(info: dict) -> str | None:
    """The predicate version a dataset's ``meta/info.json`` (as a dict) was stamped with, or None."""
    return _stamp(info.get("features", {}))[1].get(PREDICATE_VERSION_KEY)


def stored_obs_convention_version(info: dict) -> str | None:
    """The observation-convention version a dataset's ``meta/info.json`` (as a dict) was stamped with, or
    None. A dataset stamped with a predicate version but no convention version was recorded before the
    stamp existed: ``playroom-obs-v1``."""
    stamp = _stamp(info.get("features", {}))[1]
    if OBS_CONVENTION_VERSION_KEY in stamp:
        return stamp[OBS_CONVENTION_VERSION_KEY]
    return "playroom-obs-v1" if PREDICATE_VERSION_KEY in stamp else None


_WHY = {
    "predicate_version": "its task labels come from other predicates",
    "obs_convention_version": "its end-effector angles are composed differently, docs/playroom.md",
}
RERECORD = (
    "datasets are not converted (make-suite --convert is for suites and chains): re-record it (its commands "
    "are in meta/provenance.json where it has one) or use the lerobot-play version that recorded it"
)
"""The way out of an old dataset: the end of every refusal."""


def stamp_mismatch(features: dict) -> str | None:
    """``meta/info.json (features.<key>.info) has <field>=<stored>, expected <ours> (<why>)`` for the first
    stamp of ``features`` (a dataset's features dict) that differs from this code's; None if all agree or
    the dataset is unstamped."""
    from lerobot_play.datasets.features import OBS_CONVENTION_VERSION
    from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION

    key, _ = _stamp(features)
    info = {"features": features}
    found = {
        "predicate_version": (stored_predicate_version(info), PREDICATE_VERSION),
        "obs_convention_version": (stored_obs_convention_version(info), OBS_CONVENTION_VERSION),
    }
    for field, (stored, ours) in found.items():
        if stored is not None and stored != ours:
            return (
                f"meta/info.json (features.{key}.info) has {field}={stored!r}, expected {ours!r} "
                f"({_WHY[field]})"
            )
    return None


def resume_refusal(root: str | Path, features: dict) -> str | None:
    """The one-line refusal of ``--resume`` on the dataset at ``root`` (``features`` from its
    ``meta/info.json``) when it was recorded under other versions; None when it may be appended to."""
    mismatch = stamp_mismatch(features)
    if mismatch is None:
        return None
    return f"cannot resume {root}: {mismatch}; nothing was changed. Record into a new directory; {RERECORD}"


def check_predicate_version(root: str | Path, what: str) -> None:
    """Refuse a dataset recorded under another predicate version or observation convention than this code's.

    Args:
        root: the dataset directory.
        what: the command or step that would use the predicates (named in the message).

    A dataset without a stamp (written before stamping, or by another tool) passes.

    Raises:
        ValueError: naming the dataset, the stored and the expected version, and the way out.
    """
    info_path = Path(root) / "meta" / "info.json"
    if not info_path.is_file():
        return
    check_dataset_stamp(json.loads(info_path.read_text()).get("features", {}), root, what)


def check_dataset_stamp(features: dict, root: str | Path, what: str) -> None:
    """:func:`check_predicate_version` on a features dict already loaded (e.g. ``dataset_meta.features``).

    Raises:
        ValueError: ``<root>: meta/info.json (...) has <field>=<stored>, expected <ours> (...); <what> takes
            this version's data only; <how to re-record>``.
    """
    mismatch = stamp_mismatch(features)
    if mismatch is not None:
        raise ValueError(f"{root}: {mismatch}; {what} takes this version's data only; {RERECORD}")


def read_runs(root: Path) -> list[dict]:
    """The runs listed in ``root``'s run log (empty when there is none)."""
    path = root / RUNS_FILE
    return json.loads(path.read_text())["runs"] if path.is_file() else []


def write_runs(root: Path, runs: list[dict]) -> None:
    """Write the run log of the dataset at ``root``."""
    (root / RUNS_FILE).write_text(json.dumps({"runs": runs}, indent=2, sort_keys=True) + "\n")
