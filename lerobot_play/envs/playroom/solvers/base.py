"""The uniform solver interface: ``reset(obs)``, ``act(obs) -> action``, ``done``.

A solver is a closed-loop script: :meth:`ScriptedSolver.script` is a generator that yields one 8-D action
per control step and reads the *latest* observation through ``self.scene`` (a :class:`SceneState`, refreshed
before every step) and ``self.mover`` (the target mirror, :mod:`.motion`). It never touches the simulator.
Parameters a person would vary live in a frozen dataclass ``Params`` with defaults and a
``sample(rng)`` classmethod that draws them from safe ranges.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping
from typing import ClassVar, Protocol

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom.solvers.motion import Action, Mover
from lerobot_play.envs.playroom.state import SceneState


@dataclasses.dataclass(frozen=True)
class SolverParams:
    """Base of every solver's parameters (all fields have defaults).

    Attributes:
        speed: peak end-effector speed of the free moves (m/s).
        tremor: stationary std of the optional positional tremor (m per step); 0 = exact.
    """

    speed: float = 0.35
    tremor: float = 0.0

    @classmethod
    def sample(cls, rng: np.random.Generator) -> SolverParams:
        """Parameters drawn from the ranges a person would use (subclasses add their own fields)."""
        return cls(**cls._sample_fields(rng))

    @classmethod
    def _sample_fields(cls, rng: np.random.Generator) -> dict:
        return {"speed": float(rng.uniform(0.25, 0.45))}

    def __post_init__(self) -> None:
        if not (0.05 <= self.speed <= 0.6):
            raise ValueError(f"speed: expected 0.05..0.6 m/s (the action bound is 0.6), got {self.speed!r}")


class SkillContext(Protocol):
    """What the shared skills (``common.travel``, ``pushing.push_block``, ...) drive and read: a solver, or
    the play operator's context."""

    mover: Mover

    @property
    def scene(self) -> SceneState:
        """The latest scene snapshot."""
        ...


def scene_from_obs(obs) -> SceneState:
    """A :class:`SceneState` from an env observation dict (``agent_pos``, ``environment_state``), a 19-D
    vector, or a SceneState."""
    if isinstance(obs, SceneState):
        return obs
    if isinstance(obs, Mapping):
        missing = [k for k in (F.ENV_KEY_STATE, F.ENV_KEY_ENV_STATE) if k not in obs]
        if missing:
            raise ValueError(f"obs: missing keys {missing}; expected the env's state observation dict")
        return SceneState.from_observation(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    return SceneState.from_vector(np.asarray(obs))


class ScriptedSolver:
    """Base class of the task solvers.

    Args:
        params: the solver's parameters (``Params()`` defaults when None).
        rng: random generator for in-script choices and tremor (seeded 0 when None).
    """

    task: ClassVar[str] = ""
    Params: ClassVar[type[SolverParams]] = SolverParams
    # A subclass that sets ``Params`` also declares ``params: ThatParams`` for the type checker (the
    # constructor checks that ``params`` is a ``Params``).

    def __init__(self, params: SolverParams | None = None, rng: np.random.Generator | None = None):
        self.params = params if params is not None else self.Params()
        if not isinstance(self.params, self.Params):
            raise ValueError(
                f"params: expected {self.Params.__name__} for task {self.task!r}, got {type(self.params).__name__}"
            )
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.mover = Mover(self.rng, tremor=self.params.tremor)
        self._scene: SceneState | None = None
        self._start: SceneState | None = None
        self.done = False
        self._gen: Iterator[Action] | None = None

    @property
    def scene(self) -> SceneState:
        """The scene of the latest observation (refreshed by :meth:`reset` and every :meth:`act`)."""
        if self._scene is None:
            raise RuntimeError(f"{type(self).__name__}.scene: no observation yet; call reset(obs) first")
        return self._scene

    @property
    def start(self) -> SceneState:
        """The scene of the observation the attempt started from (set by :meth:`reset`)."""
        if self._start is None:
            raise RuntimeError(f"{type(self).__name__}.start: no observation yet; call reset(obs) first")
        return self._start

    def reset(self, obs) -> None:
        """Start a new attempt from the observation ``obs`` (see :func:`scene_from_obs`)."""
        self._scene = self._start = scene_from_obs(obs)
        self.mover.sync(self.scene.agent_pos(), reset=True)
        self.done = False
        self._gen = self.script()

    def act(self, obs) -> np.ndarray:
        """The next 8-D float32 action (within the action bounds) for the observation ``obs``.

        After the script has finished (``done``) it returns actions that hold the targets.
        """
        if self._gen is None:
            raise RuntimeError(f"{type(self).__name__}.act: call reset(obs) first")
        self._scene = scene_from_obs(obs)
        self.mover.sync(self.scene.agent_pos())
        if not self.done:
            try:
                return next(self._gen)
            except StopIteration:
                self.done = True
        return self.mover.idle()

    def script(self) -> Iterator[Action]:
        """The task's closed-loop behaviour (one action per step); subclasses implement it."""
        raise NotImplementedError
