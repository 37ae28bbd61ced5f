"""Multi-step chains (MCIL Chain-N, CALVIN): a start state plus an ordered list of (task, goal) subtasks.

A chain is generated physically: a free-play scene is sampled (``env.reset(seed=s)``, ``task=None``), then
tasks are drawn in random order and each one's scripted solver is run from where the previous one left
the scene; a task is kept when its predicate, taken between the state at the previous subtask's success
(its *sub-start*) and now, holds within :data:`SUBTASK_STEPS` steps; its goal is the observed 19-D state
at that first success, which is also the next subtask's sub-start. The solver then finishes its script
(it lets go, lifts the hand) before the next one starts. A task whose solver fails is undone (the physics
state is restored) and the next candidate is tried; tasks do not repeat inside a chain. Candidates are
tried least-used first (counts over the chains generated so far, random order among equals), so the
always-feasible button presses do not crowd out the tasks with narrow preconditions.

The shipped file holds :data:`MAX_CHAIN_LENGTH`-step chains; ``chain_N`` (N = 2..5) evaluates the first N
subtasks of each (CALVIN reports its 5-chains the same way). Files: ``suite/chains_<version>.npz`` (per
chain: ``physics_state`` (C, S), ``start_obs`` (C, 19), ``tasks`` (C, 5) task indices, ``goals``
(C, 5, 19), ``steps`` (C, 5), ``seed`` (C,)) + ``suite/chains_<version>.json`` (versions, seeds, names).

:class:`PlayroomChainEnv` runs one chain per episode: ``goal`` is the current subgoal; when the current
subtask's predicate holds the env counts it (reward 1), re-snapshots the next subtask's start and switches
``goal``; ``info["subtasks_done"]`` every step (also as ``info["metrics"]``, which ``lerobot-eval`` reports
per episode); ``is_success`` only once the whole chain is done.
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.instances import TaskInstance
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.suite import SUITE_DIR, check_obs_convention
from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION, TASK_NAMES, get_task

CHAIN_LENGTHS = (2, 3, 4, 5)
"""Chain lengths exposed as env tasks ``chain_2`` .. ``chain_5``."""
MAX_CHAIN_LENGTH = max(CHAIN_LENGTHS)
"""Subtasks per generated chain (shorter chains are its prefixes)."""
SUBTASK_STEPS = 240
"""Control steps per subtask: the solver's budget at generation, the chain env's time limit per subtask."""
FINISH_STEPS = 120
"""Steps a solver may take after its first success to finish its script (let go, lift) at generation."""
CHAIN_SEED = 200_000
"""Base seed of the shipped chains (the suite uses 100000-117999, tests 0-99)."""
DEFAULT_VERSION = "v1"
GENERATOR_VERSION = "playroom-chains-generator-v2"
"""v2: candidates least-used first (v1: uniform random order)."""


def chain_task_name(length: int) -> str:
    """The env task name of the chains of ``length`` subtasks (``chain_<length>``)."""
    return f"chain_{length}"


@dataclass(frozen=True, kw_only=True, eq=False)
class ChainInstance:
    """A chain: start physics state and ordered (task, goal) subtasks.

    Attributes:
        physics_state: ``PlayroomPhysics.get_state()`` at the chain start.
        start_obs: the 19-D observed state at the start (the first subtask's sub-start).
        tasks: subtask names, in order.
        goals: (N, 19) goal of each subtask (the state at its first success = the next one's sub-start).
        predicate_version: ``tasks.PREDICATE_VERSION`` the chain was generated with.
        meta: provenance (seed, steps per subtask, ...).
    """

    physics_state: np.ndarray
    start_obs: np.ndarray
    tasks: tuple[str, ...]
    goals: np.ndarray
    predicate_version: str
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        goals = np.asarray(self.goals, dtype=np.float64)
        if goals.shape != (len(self.tasks), F.FULL_STATE_DIM) or not self.tasks:
            raise ValueError(
                f"goals: expected shape ({len(self.tasks)}, {F.FULL_STATE_DIM}), got {goals.shape}"
            )
        for name in self.tasks:
            get_task(name)
        object.__setattr__(self, "goals", goals)
        object.__setattr__(self, "tasks", tuple(self.tasks))
        object.__setattr__(self, "physics_state", np.asarray(self.physics_state, dtype=np.float64))
        object.__setattr__(self, "start_obs", np.asarray(self.start_obs, dtype=np.float64))

    def __len__(self) -> int:
        return len(self.tasks)

    def sub_starts(self) -> np.ndarray:
        """(N, 19) state each subtask's predicate is compared against: the start, then the previous goals."""
        return np.concatenate([self.start_obs[None], self.goals[:-1]])

    def prefix(self, length: int) -> ChainInstance:
        """The chain of its first ``length`` subtasks."""
        if not 1 <= length <= len(self):
            raise ValueError(f"length: expected 1..{len(self)}, got {length}")
        meta = {**self.meta, "length": length}
        return ChainInstance(
            physics_state=self.physics_state,
            start_obs=self.start_obs,
            tasks=self.tasks[:length],
            goals=self.goals[:length],
            predicate_version=self.predicate_version,
            meta=meta,
        )


# ---------------------------------------------------------------------------------------------- generation
def _run_subtask(env: PlayroomEnv, task: str, rng: np.random.Generator, obs: dict, sub_start: np.ndarray):
    """Run ``task``'s solver from now, its predicate taken against the 19-D ``sub_start``; return
    (goal, steps, obs after the script) or None on failure (or if the predicate already holds now)."""
    from lerobot_play.envs.playroom.solvers import make_solver

    predicate, start = get_task(task).predicate, SceneState.from_vector(sub_start)
    if predicate(start, start) or predicate(start, env.snapshot()):
        return None
    solver = make_solver(task, rng=rng)
    solver.reset(obs)
    goal, steps = None, 0
    for step in range(1, SUBTASK_STEPS + FINISH_STEPS + 1):
        obs, _, terminated, _, info = env.step(solver.act(obs))
        if terminated and info["physics_unstable"]:
            return None
        if goal is None and predicate(start, env.snapshot()):
            goal, steps = (
                np.concatenate([obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE]]).astype(np.float64),
                step,
            )
        if goal is None and (step >= SUBTASK_STEPS or solver.done):
            return None
        if goal is not None and solver.done:
            break
    return goal, steps, obs


def generate_chain(
    env: PlayroomEnv, seed: int, length: int = MAX_CHAIN_LENGTH, usage: dict[str, int] | None = None
) -> ChainInstance | None:
    """One chain of ``length`` subtasks from the free-play scene of ``seed`` (None if it dead-ends).

    ``env`` is a free-play :class:`PlayroomEnv` (``task=None``, no instances, ``terminate_on_success=False``);
    ``usage`` (task -> times used so far) orders the candidates least-used first; it is updated.
    """
    usage = {} if usage is None else usage
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    start_state, start_obs = env.physics.get_state(), env.physics.observation_vector()
    tasks: list[str] = []
    goals: list[np.ndarray] = []
    steps: list[int] = []
    while len(tasks) < length:
        saved = env.physics.get_state()
        order = rng.permutation(len(TASK_NAMES))
        for index in sorted(order, key=lambda i: usage.get(TASK_NAMES[int(i)], 0)):  # stable: random ties
            task = TASK_NAMES[int(index)]
            if task in tasks:
                continue
            sub_start = goals[-1] if goals else start_obs
            env.controller.reset()  # every candidate starts with the target on the hand (replayable)
            result = _run_subtask(
                env, task, np.random.default_rng([seed, len(tasks), int(index)]), obs, sub_start
            )
            if result is not None:
                goal, n, obs = result
                tasks.append(task)
                goals.append(goal)
                steps.append(n)
                break
            env.physics.set_state(saved)
        else:
            return None
    for task in tasks:
        usage[task] = usage.get(task, 0) + 1
    return ChainInstance(
        physics_state=start_state,
        start_obs=start_obs,
        tasks=tuple(tasks),
        goals=np.stack(goals),
        predicate_version=PREDICATE_VERSION,
        meta={"seed": int(seed), "steps": steps, "generator": GENERATOR_VERSION},
    )


def generate_chains(n_chains: int, seed: int = CHAIN_SEED, max_attempts: int | None = None):
    """``n_chains`` chains of :data:`MAX_CHAIN_LENGTH` from seeds ``seed, seed + 1, ...``: (chains, skipped)."""
    if n_chains < 1:
        raise ValueError(f"n_chains: expected >= 1, got {n_chains}")
    env = PlayroomEnv(task=None, max_episode_steps=10**6, terminate_on_success=False)
    chains: list[ChainInstance] = []
    skipped: list[int] = []
    usage: dict[str, int] = {}
    for k in range(max_attempts or 2 * n_chains + 10):
        chain = generate_chain(env, seed + k, usage=usage)
        if chain is None:
            skipped.append(seed + k)
            continue
        chains.append(chain)
        if len(chains) == n_chains:
            break
    env.close()
    if len(chains) < n_chains:
        raise ValueError(f"n_chains: only {len(chains)} of {n_chains} chains could be generated")
    return chains, skipped


def chain_paths(version: str = DEFAULT_VERSION, directory: Path | str = SUITE_DIR) -> tuple[Path, Path]:
    """The (``.npz``, ``.json``) files of a chains version."""
    directory = Path(directory)
    return directory / f"chains_{version}.npz", directory / f"chains_{version}.json"


def save_chains(chains: list[ChainInstance], skipped: list[int], version: str, directory=SUITE_DIR):
    """Write the chains as ``chains_<version>.npz`` + ``.json`` (manifest) in ``directory``."""
    npz_path, json_path = chain_paths(version, directory)
    npz_path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(
        npz_path,
        physics_state=np.stack([c.physics_state for c in chains]),
        start_obs=np.stack([c.start_obs for c in chains]),
        tasks=np.array([[TASK_NAMES.index(t) for t in c.tasks] for c in chains], dtype=np.int16),
        goals=np.stack([c.goals for c in chains]),
        steps=np.array([c.meta["steps"] for c in chains], dtype=np.int32),
        seed=np.array([c.meta["seed"] for c in chains], dtype=np.int64),
    )
    manifest = {
        "chains_version": version,
        "generator_version": GENERATOR_VERSION,
        "predicate_version": PREDICATE_VERSION,
        "obs_convention_version": F.OBS_CONVENTION_VERSION,
        "subtask_steps": SUBTASK_STEPS,
        "n_chains": len(chains),
        "length": MAX_CHAIN_LENGTH,
        "skipped_seeds": [int(s) for s in skipped],
        "chains": [{"seed": c.meta["seed"], "tasks": list(c.tasks)} for c in chains],
    }
    json_path.write_text(json.dumps(manifest, indent=1) + "\n")
    return npz_path, json_path


# ---------------------------------------------------------------------------------------------- loading
def load_chains(length: int, version: str = DEFAULT_VERSION, directory: Path | str | None = None):
    """The shipped chains cut to their first ``length`` subtasks (a fresh list; files parsed once).

    Raises:
        ValueError: bad ``length``, or chains made with another predicate version (regenerate them) or
            observation convention (convert them, :func:`~.suite.convert_suite_file`).
        FileNotFoundError: the version's files are missing.
    """
    if length not in range(1, MAX_CHAIN_LENGTH + 1):
        raise ValueError(f"length: expected 1..{MAX_CHAIN_LENGTH}, got {length!r}")
    return [c.prefix(length) for c in _load_cached(version, str(directory or SUITE_DIR))]


@functools.lru_cache(maxsize=4)
def _load_cached(version: str, directory: str) -> tuple[ChainInstance, ...]:
    npz_path, json_path = chain_paths(version, directory)
    if not npz_path.is_file() or not json_path.is_file():
        raise FileNotFoundError(f"version: no chains {version!r} in {directory} (chains_{version}.npz/.json)")
    manifest = json.loads(json_path.read_text())
    if manifest.get("predicate_version") != PREDICATE_VERSION:
        raise ValueError(
            f"chains {version!r}: predicate_version {manifest.get('predicate_version')!r} does not match "
            f"tasks.PREDICATE_VERSION {PREDICATE_VERSION!r}; regenerate them (docs/chains_robustness.md)"
        )
    check_obs_convention(manifest, f"chains {version!r}", npz_path)
    with np.load(npz_path) as d:
        return tuple(
            ChainInstance(
                physics_state=d["physics_state"][i],
                start_obs=d["start_obs"][i],
                tasks=tuple(TASK_NAMES[int(t)] for t in d["tasks"][i]),
                goals=d["goals"][i],
                predicate_version=manifest["predicate_version"],
                meta={"seed": int(d["seed"][i]), "steps": d["steps"][i].tolist(), "chains_version": version},
            )
            for i in range(len(d["seed"]))
        )


# ---------------------------------------------------------------------------------------------- env
class PlayroomChainEnv(PlayroomEnv):
    """The Playroom running one chain per episode (``task`` = ``chain_<N>``).

    ``reset(seed=s)`` takes chain ``s mod C`` (an unseeded reset draws one); ``goal`` is the current
    subgoal; the time limit is ``steps_per_subtask * N``. Per step: ``reward`` = 1 when a subtask
    completes (so an episode's summed reward is the number of subtasks done), ``info["subtasks_done"]``,
    ``info["subtask"]`` (index of the current one), ``info["is_success"]`` once all N are done.

    Args:
        chains: the chains (all of the same length N).
        steps_per_subtask: time-limit share of each subtask (control steps).
        terminate_on_success: end the episode when the whole chain is done.
        **kwargs: the other :class:`PlayroomEnv` arguments (``obs_type``, ``reset_mode``,
            ``ee_perturbation_m``, ...); ``task``, ``instances``, ``max_episode_steps`` are set here.
    """

    def __init__(
        self,
        chains: list[ChainInstance],
        steps_per_subtask: int = SUBTASK_STEPS,
        terminate_on_success: bool = True,
        **kwargs,
    ):
        lengths = {len(c) for c in chains}
        if not chains or len(lengths) != 1:
            raise ValueError(
                f"chains: expected a non-empty list of equal-length chains, got lengths {lengths}"
            )
        for key in ("task", "instances", "max_episode_steps"):
            if key in kwargs:
                raise ValueError(f"{key}: set by PlayroomChainEnv, got {kwargs[key]!r}")
        kwargs["include_goal"] = True
        self.chain_length = lengths.pop()
        super().__init__(
            task=None,
            max_episode_steps=steps_per_subtask * self.chain_length,
            terminate_on_success=False,
            **kwargs,
        )
        self._chains = tuple(chains)
        self._chain_done_terminates = terminate_on_success
        self.task = chain_task_name(self.chain_length)
        self.chain: ChainInstance = self._chains[0]
        self.subtasks_done = 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        options = dict(options or {})
        if "instance" in options:
            raise ValueError(
                "options['instance']: a chain env picks its chains itself (use options['chain'])"
            )
        chain = options.pop("chain", None)
        if chain is not None and (not isinstance(chain, ChainInstance) or len(chain) != self.chain_length):
            raise ValueError(
                f"options['chain']: expected a ChainInstance of {self.chain_length} subtasks, got {chain!r}"
            )
        if chain is None:
            n = len(self._chains)
            if seed is not None:
                index = seed % n
            else:  # unseeded: draw with the env's generator (seeded by an earlier reset)
                index = int(self.np_random.integers(n))
            chain = self._chains[index]
        first = TaskInstance(
            task=chain.tasks[0],
            physics_state=chain.physics_state,
            goal=chain.goals[0],
            predicate_version=chain.predicate_version,
        )
        obs, info = super().reset(seed=seed, options={**options, "instance": first})
        self.chain, self.subtasks_done = chain, 0
        self.task_description = get_task(chain.tasks[0]).description
        return obs, self._chain_info(info)

    def step(self, action):
        obs, _, terminated, truncated, info = super().step(action)
        reward = 0.0
        if info["is_success"] and self.subtasks_done < len(self.chain):
            self.subtasks_done += 1
            reward = 1.0
            if self.subtasks_done < len(self.chain):
                nxt = self.chain.tasks[self.subtasks_done]
                goal = self._begin_subtask(nxt, self.chain.goals[self.subtasks_done])
                self.task_description = get_task(nxt).description
                obs[F.ENV_KEY_GOAL] = goal.astype(np.float32)
                if self.overview:
                    self._draw_overview(obs)  # with the next subgoal
            else:
                self._episode_task = None  # chain done: no predicate is checked any more
        info = self._chain_info(info)
        terminated = terminated or (info["is_success"] and self._chain_done_terminates)
        return obs, reward, terminated, truncated, info

    def _chain_info(self, info: dict) -> dict:
        info["is_success"] = self.subtasks_done == len(self.chain)
        info["subtasks_done"] = self.subtasks_done
        info["subtask"] = min(self.subtasks_done, len(self.chain) - 1)
        info["metrics"] = {"subtasks_done": float(self.subtasks_done)}  # LeRobot 0.7: per-episode metrics
        return info


@dataclass
class MakeChainsConfig:
    """``python -m lerobot_play.envs.playroom.chains --n_chains=24 --version=v1``.

    Args:
        n_chains: chains of :data:`MAX_CHAIN_LENGTH` subtasks to generate.
        seed: first seed (chain k tries seed + k, skipping dead ends).
        version: written as ``suite/chains_<version>.{npz,json}``.
        directory: output folder (default: the packaged ``suite/``).
    """

    n_chains: int = 24
    seed: int = CHAIN_SEED
    version: str = DEFAULT_VERSION
    directory: Path = SUITE_DIR


def main(argv: list[str] | None = None) -> None:
    import draccus

    cfg = draccus.parse(config_class=MakeChainsConfig, args=argv)
    chains, skipped = generate_chains(cfg.n_chains, cfg.seed)
    for path in save_chains(chains, skipped, cfg.version, cfg.directory):
        print(f"wrote {path}")
    print(f"{len(chains)} chains, skipped seeds {skipped}")


if __name__ == "__main__":
    main()


__all__ = [
    "CHAIN_LENGTHS",
    "ChainInstance",
    "PlayroomChainEnv",
    "chain_task_name",
    "generate_chains",
    "load_chains",
    "save_chains",
]
