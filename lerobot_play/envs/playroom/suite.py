"""The held-out evaluation suite: fixed, versioned task instances (start state + goal) for every task.

Each instance is a start state drawn from the task's start distribution (``env.reset(seed=s)``, the full
MuJoCo integration state) and a 19-D goal produced by physically running the task's scripted solver
(:mod:`.solvers`, parameters randomised from ``np.random.default_rng(s)``) from that start: **the goal is
the observed state at the first step at which the task predicate holds**. Starts whose solver run failed
within the episode length are skipped (and listed in the manifest). Task ``i`` (in ``tasks.TASKS`` order)
uses the seeds ``seed + i * SEED_STRIDE + k``, k = 0, 1, ...; the tests use seeds 0-99, disjoint from the
shipped suite's ``SUITE_SEED`` = 100000.

Files (``suite/suite_<version>.npz`` + ``suite/suite_<version>.json``): per task the arrays
``<task>/physics_state`` (N, S) float64, ``<task>/goal`` (N, 19) float64, ``<task>/seed`` (N,) int64 and
``<task>/steps`` (N,) int32 (steps to success); the JSON manifest records the suite, generator,
predicate and observation-convention versions, the seeds and the skipped seeds. :func:`load_suite`
validates and caches them.

A suite or chains file whose 19-D vectors use the ``playroom-obs-v1`` end-effector angles (manifest
without ``obs_convention_version``) is converted in place with :func:`convert_suite_file`, or
``lerobot-play make-suite --convert=PATH.npz``.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

from lerobot_play.datasets.features import OBS_CONVENTION_VERSION
from lerobot_play.envs.playroom.instances import TaskInstance
from lerobot_play.envs.playroom.state import euler_xyz_to_matrix, matrix_to_ee_euler
from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION, TASK_NAMES

SUITE_DIR = Path(__file__).parent / "suite"
"""Where the packaged suite files live."""
DEFAULT_VERSION = "v1"
"""Suite version :func:`load_suite` reads by default."""
GENERATOR_VERSION = "playroom-suite-generator-v1"
"""Version of :func:`generate_suite` (bump when the procedure or the solvers change the instances)."""
SUITE_SEED = 100_000
"""Base seed of the shipped suite (tests use seeds below it)."""
SEED_STRIDE = 1_000
"""Seeds reserved per task: task ``i`` draws from ``[seed + i * SEED_STRIDE, seed + (i + 1) * SEED_STRIDE)``."""
EPISODE_LENGTH = 240
"""Control steps the solver gets to reach the goal (8 s at 30 Hz, the eval episode length)."""
GOAL_DEFINITION = "19-D observed state at the first step where the task predicate holds"


def suite_paths(version: str = DEFAULT_VERSION, directory: Path | str = SUITE_DIR) -> tuple[Path, Path]:
    """The (``.npz``, ``.json``) files of a suite version."""
    directory = Path(directory)
    return directory / f"suite_{version}.npz", directory / f"suite_{version}.json"


# ---------------------------------------------------------------------------------------------- generation
def run_solver(env, task: str, obs: dict, seed: int, episode_length: int = EPISODE_LENGTH):
    """Run ``task``'s scripted solver (parameters from ``default_rng(seed)``) from the env's current episode.

    Returns:
        ``(goal, steps, solver name)``: the 19-D observed state at the first step at which the predicate
        holds and that step; None when the episode ends first.
    """
    from lerobot_play.envs.playroom.solvers import make_solver

    solver = make_solver(task, rng=np.random.default_rng(seed))
    solver.reset(obs)
    for step in range(1, episode_length + 1):
        obs, _, terminated, _, info = env.step(solver.act(obs))
        if info["is_success"]:
            goal = np.concatenate([obs["agent_pos"], obs["environment_state"]]).astype(np.float64)
            return goal, step, type(solver).__name__
        if terminated:
            return None
    return None


def solve_instance(env, task: str, seed: int, episode_length: int = EPISODE_LENGTH) -> TaskInstance | None:
    """Sample a start of ``task`` with ``seed``, run its solver, and return the instance (None on failure).

    ``env`` is a :class:`PlayroomEnv` for ``task`` (without instances).
    """
    obs, _ = env.reset(seed=seed)
    start = env.make_instance(meta={})
    solved = run_solver(env, task, obs, seed, episode_length)
    if solved is None:
        return None
    goal, steps, solver = solved
    meta = {"seed": int(seed), "steps": steps, "solver": solver, "generator": GENERATOR_VERSION}
    return TaskInstance(
        task=task,
        physics_state=start.physics_state,
        goal=goal,
        predicate_version=PREDICATE_VERSION,
        meta=meta,
    )


def generate_suite(
    n_per_task: int,
    seed: int = SUITE_SEED,
    tasks: list[str] | tuple[str, ...] = TASK_NAMES,
    max_attempts: int | None = None,
    episode_length: int = EPISODE_LENGTH,
    progress: Callable[[int], object] | None = None,
) -> tuple[dict[str, list[TaskInstance]], dict[str, list[int]]]:
    """Generate ``n_per_task`` instances for each task: (instances by task, skipped seeds by task).

    Raises:
        ValueError: for a bad count, an unknown task, or a task that could not reach ``n_per_task``
            successes within ``max_attempts`` starts (default ``2 * n_per_task + 10``).
    """
    from lerobot_play.envs.playroom.env import PlayroomEnv

    if n_per_task < 1:
        raise ValueError(f"n_per_task: expected >= 1, got {n_per_task}")
    unknown = [t for t in tasks if t not in TASK_NAMES]
    if unknown:
        raise ValueError(f"tasks: unknown {unknown}; expected names from {list(TASK_NAMES)}")
    max_attempts = max_attempts or 2 * n_per_task + 10
    if max_attempts > SEED_STRIDE:
        raise ValueError(f"max_attempts: expected <= {SEED_STRIDE} (seeds per task), got {max_attempts}")
    out: dict[str, list[TaskInstance]] = {}
    skipped: dict[str, list[int]] = {}
    for task in tasks:
        env = PlayroomEnv(task=task, max_episode_steps=episode_length)
        base = seed + TASK_NAMES.index(task) * SEED_STRIDE
        out[task], skipped[task] = [], []
        for k in range(max_attempts):
            inst = solve_instance(env, task, base + k, episode_length)
            if inst is None:
                skipped[task].append(base + k)
                continue
            out[task].append(inst)
            if progress is not None:
                progress(1)
            if len(out[task]) == n_per_task:
                break
        env.close()
        if len(out[task]) < n_per_task:
            raise ValueError(
                f"task {task!r}: only {len(out[task])} of {n_per_task} solver runs succeeded in {max_attempts} "
                "starts; the solver or the scene is broken"
            )
    return out, skipped


PROTOCOLS = ("neutral", "play")
"""Where a suite's instances start: ``neutral`` (arm at home in a sampled scene, MCIL) or ``play`` (where
held-out play is at a task attempt's start, LfP; :mod:`.play_suite`)."""


def save_suite(
    instances: dict[str, list[TaskInstance]],
    skipped: dict[str, list[int]],
    npz_path: Path | str,
    version: str,
    seed: int,
    protocol: str = "neutral",
    generator_version: str = GENERATOR_VERSION,
    baselines: dict[str, dict[str, float]] | None = None,
) -> tuple[Path, Path]:
    """Write a suite as ``<npz_path>`` (compressed arrays) + ``<npz_path minus .npz>.json`` (manifest).

    ``baselines`` (``{"still"|"random": {task: success rate}}``, :mod:`.suite_baselines`) go into the
    manifest when given.
    """
    if protocol not in PROTOCOLS:
        raise ValueError(f"protocol: expected one of {list(PROTOCOLS)}, got {protocol!r}")
    npz_path = Path(npz_path)
    npz_path.parent.mkdir(parents=True, exist_ok=True)
    arrays: dict[str, np.ndarray] = {}
    manifest_tasks: dict[str, dict] = {}
    for task, insts in instances.items():
        arrays[f"{task}/physics_state"] = np.stack([i.physics_state for i in insts])
        arrays[f"{task}/goal"] = np.stack([i.goal for i in insts])
        arrays[f"{task}/seed"] = np.array([i.meta["seed"] for i in insts], dtype=np.int64)
        arrays[f"{task}/steps"] = np.array([i.meta["steps"] for i in insts], dtype=np.int32)
        manifest_tasks[task] = {
            "n": len(insts),
            "seeds": [int(i.meta["seed"]) for i in insts],
            "skipped_seeds": [int(s) for s in skipped.get(task, [])],
            "mean_steps_to_success": float(np.mean(arrays[f"{task}/steps"])),
            "solver": insts[0].meta["solver"],
        }
        if protocol == "play":
            manifest_tasks[task]["play_seeds"] = sorted({int(i.meta["play_seed"]) for i in insts})
    np.savez_compressed(npz_path, **arrays)  # type: ignore[arg-type]  # numpy's stub: a key could be allow_pickle
    manifest = {
        "suite_version": version,
        "protocol": protocol,
        "generator_version": generator_version,
        "predicate_version": PREDICATE_VERSION,
        "obs_convention_version": OBS_CONVENTION_VERSION,
        "seed": seed,
        "seed_stride": SEED_STRIDE,
        "episode_length": EPISODE_LENGTH,
        "goal": GOAL_DEFINITION,
        "state_size": int(next(iter(arrays.values())).shape[1]) if arrays else 0,
        "tasks": manifest_tasks,
    }
    if baselines is not None:
        manifest["baseline_success"] = baselines
    json_path = npz_path.with_suffix(".json")
    json_path.write_text(json.dumps(manifest, indent=1) + "\n")
    return npz_path, json_path


# ---------------------------------------------------------------------------------------------- conventions
OBS_CONVENTION_V1 = "playroom-obs-v1"
"""The observation convention of manifests that name none (the EE angles composed as the block's)."""


def manifest_obs_convention(manifest: dict) -> str:
    """The observation-convention version a suite or chains manifest names (none: ``playroom-obs-v1``)."""
    return str(manifest.get("obs_convention_version", OBS_CONVENTION_V1))


def check_obs_convention(manifest: dict, what: str, path: Path | str) -> None:
    """Refuse a suite or chains manifest of another observation convention than this code's.

    Raises:
        ValueError: naming the file, the stored and the expected version, and the conversion command.
    """
    stored = manifest_obs_convention(manifest)
    if stored != OBS_CONVENTION_VERSION:
        raise ValueError(
            f"{what}: obs_convention_version {stored!r} does not match the current "
            f"{OBS_CONVENTION_VERSION!r} (its goals' end-effector angles are composed differently); convert "
            f"it with `lerobot-play make-suite --convert={path}`"
        )


def convert_ee_euler_v1_to_v2(euler) -> tuple[float, float, float]:
    """End-effector (roll, pitch, yaw) of ``playroom-obs-v1`` (R = Rz(yaw) Ry(pitch) Rx(roll)) in
    ``playroom-obs-v2`` (R = Rz(yaw) Rx(roll) Ry(pitch), :func:`~.state.ee_euler_to_matrix`): the same
    rotation, exact to float64 rounding."""
    return matrix_to_ee_euler(euler_xyz_to_matrix(np.asarray(euler, dtype=np.float64)))


def convert_states_v1_to_v2(states: np.ndarray) -> np.ndarray:
    """``states`` (..., D >= 6: 19-D vectors or 8-D robot states) with dims 3-5 (the EE angles) converted
    from ``playroom-obs-v1`` to ``playroom-obs-v2``; the other dims are copied. The result keeps the dtype
    of ``states``; float64 states get float32-rounded angles, as the env's float32 observation reports
    them (the shipped goals are float32 observations stored as float64)."""
    states = np.asarray(states)
    if states.ndim < 1 or states.shape[-1] < 6 or states.dtype.kind != "f":
        raise ValueError(f"states: expected a float array (..., D >= 6), got {states.dtype} {states.shape}")
    out = states.copy()
    flat = out.reshape(-1, states.shape[-1])
    for row in flat:
        if not np.isfinite(row[3:6]).all():
            raise ValueError(f"states: expected finite end-effector angles, got {row[3:6].tolist()}")
        row[3:6] = np.asarray(convert_ee_euler_v1_to_v2(row[3:6]), dtype=np.float32)
    return flat.reshape(states.shape)


def convert_suite_file(npz_path: Path | str) -> tuple[Path, Path]:
    """Convert a ``playroom-obs-v1`` suite file (``suite_*.npz``: ``<task>/goal``) or chains file
    (``chains_*.npz``: ``goals`` and ``start_obs``) to the current observation convention, in place, and
    stamp ``obs_convention_version`` in its ``.json`` manifest. Physics states, seeds and steps are kept.

    Raises:
        FileNotFoundError: naming a missing file.
        ValueError: when the file already has the current convention, or holds no 19-D vectors.
    """
    npz_path = Path(npz_path)
    json_path = npz_path.with_suffix(".json")
    for path in (npz_path, json_path):
        if not path.is_file():
            raise FileNotFoundError(f"{path} does not exist (a suite is a .npz with its .json manifest)")
    manifest = json.loads(json_path.read_text())
    stored = manifest_obs_convention(manifest)
    if stored == OBS_CONVENTION_VERSION:
        raise ValueError(f"{npz_path}: already obs_convention_version {stored!r}; nothing to convert")
    if stored != OBS_CONVENTION_V1:
        raise ValueError(f"{npz_path}: obs_convention_version {stored!r}: expected {OBS_CONVENTION_V1!r}")
    with np.load(npz_path) as data:
        arrays = {key: data[key] for key in data.files}
    keys = [k for k in arrays if k.endswith("/goal") or k in ("goals", "start_obs")]
    if not keys:
        raise ValueError(f"{npz_path}: no goal vectors (<task>/goal, goals, start_obs) to convert")
    for key in keys:
        arrays[key] = convert_states_v1_to_v2(arrays[key])
    tmp_npz = npz_path.with_name(npz_path.name + ".tmp.npz")
    np.savez_compressed(tmp_npz, **arrays)
    manifest = _with_convention(manifest)
    tmp_json = json_path.with_name(json_path.name + ".tmp")
    tmp_json.write_text(json.dumps(manifest, indent=1) + "\n")
    tmp_npz.replace(npz_path)
    tmp_json.replace(json_path)
    _load_cached.cache_clear()
    return npz_path, json_path


def _with_convention(manifest: dict) -> dict:
    """``manifest`` with the current ``obs_convention_version``, placed after ``predicate_version``."""
    out: dict = {}
    for key, value in manifest.items():
        out[key] = value
        if key == "predicate_version":
            out["obs_convention_version"] = OBS_CONVENTION_VERSION
    out["obs_convention_version"] = OBS_CONVENTION_VERSION
    return out


# ---------------------------------------------------------------------------------------------- loading
def load_suite(
    version: str = DEFAULT_VERSION, directory: Path | str | None = None
) -> dict[str, list[TaskInstance]]:
    """The suite's instances by task name (in ``TASK_NAMES`` order); parsed once per process, fresh lists.

    Raises:
        FileNotFoundError: when the version's files are missing (naming the available versions).
        ValueError: when the suite's predicate version differs from ``tasks.PREDICATE_VERSION``, or the
            files are inconsistent.
    """
    directory = Path(directory or SUITE_DIR)
    npz_path, json_path = suite_paths(version, directory)
    if not npz_path.is_file() or not json_path.is_file():
        found = sorted(p.stem.removeprefix("suite_") for p in directory.glob("suite_*.json"))
        raise FileNotFoundError(f"version: no suite {version!r} in {directory}; available: {found}")
    return load_suite_file(npz_path)


def load_suite_file(npz_path: Path | str) -> dict[str, list[TaskInstance]]:
    """The instances of the suite file ``npz_path`` (its ``.json`` manifest beside it), by task name.

    Raises:
        FileNotFoundError: naming the missing file.
        ValueError: for another predicate version or observation convention, or inconsistent files.
    """
    npz_path = Path(npz_path)
    for path in (npz_path, npz_path.with_suffix(".json")):
        if not path.is_file():
            raise FileNotFoundError(
                f"suite_path: {path} does not exist (a suite is a .npz with its .json manifest)"
            )
    loaded = _load_cached(str(npz_path.resolve()))
    return {task: list(insts) for task, insts in loaded.items()}


def suite_protocol(npz_path: Path | str) -> str:
    """The protocol a suite file's manifest names (files without one are neutral-start suites)."""
    manifest = json.loads(Path(npz_path).with_suffix(".json").read_text())
    return str(manifest.get("protocol", "neutral"))


@functools.lru_cache(maxsize=8)
def _load_cached(npz_file: str) -> dict[str, tuple[TaskInstance, ...]]:
    npz_path = Path(npz_file)
    manifest = json.loads(npz_path.with_suffix(".json").read_text())
    version = manifest.get("suite_version", npz_path.stem)
    if manifest.get("predicate_version") != PREDICATE_VERSION:
        raise ValueError(
            f"suite {version!r}: predicate_version {manifest.get('predicate_version')!r} does not match the "
            f"current tasks.PREDICATE_VERSION {PREDICATE_VERSION!r}; regenerate it with `lerobot-play make-suite`"
        )
    check_obs_convention(manifest, f"suite {version!r}", npz_path)
    out: dict[str, tuple[TaskInstance, ...]] = {}
    with np.load(npz_path) as data:
        for task in TASK_NAMES:
            if task not in manifest["tasks"]:
                continue
            states, goals = data[f"{task}/physics_state"], data[f"{task}/goal"]
            seeds, steps = data[f"{task}/seed"], data[f"{task}/steps"]
            if not (len(states) == len(goals) == len(seeds) == len(steps) == manifest["tasks"][task]["n"]):
                raise ValueError(f"suite {version!r}: task {task!r} has inconsistent array lengths")
            out[task] = tuple(
                TaskInstance(
                    task=task,
                    physics_state=states[i],
                    goal=goals[i],
                    predicate_version=manifest["predicate_version"],
                    meta={
                        "seed": int(seeds[i]),
                        "steps": int(steps[i]),
                        "suite_version": version,
                        "protocol": manifest.get("protocol", "neutral"),
                        "generator": manifest["generator_version"],
                    },
                )
                for i in range(len(states))
            )
    return out


__all__ = [
    "OBS_CONVENTION_V1",
    "PROTOCOLS",
    "SUITE_SEED",
    "generate_suite",
    "load_suite",
    "check_obs_convention",
    "convert_ee_euler_v1_to_v2",
    "convert_states_v1_to_v2",
    "convert_suite_file",
    "load_suite_file",
    "run_solver",
    "save_suite",
    "solve_instance",
    "suite_paths",
    "suite_protocol",
]
