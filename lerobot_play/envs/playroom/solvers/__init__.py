"""Scripted closed-loop solvers for the 18 Playroom tasks (the canonical "task skills").

Usage::

    solver = make_solver("open_drawer", rng=np.random.default_rng(0))  # randomised parameters
    solver.reset(obs)
    while not solver.done:
        obs, *_ = env.step(solver.act(obs))

``SOLVERS`` maps every task name (``tasks.TASK_NAMES``) to its solver class; see docs/tasks.md.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from lerobot_play.envs.playroom.solvers.base import ScriptedSolver, SolverParams, scene_from_obs
from lerobot_play.envs.playroom.solvers.buttons import PushBlueSolver, PushGreenSolver, PushRedSolver
from lerobot_play.envs.playroom.solvers.fixtures import (
    CloseDrawerSolver,
    CloseSlidingSolver,
    OpenDrawerSolver,
    OpenSlidingSolver,
)
from lerobot_play.envs.playroom.solvers.grasping import GraspFlatSolver, GraspLiftSolver, GraspUprightSolver
from lerobot_play.envs.playroom.solvers.pushing import (
    KnockSolver,
    SweepLeftSolver,
    SweepRightSolver,
    SweepSolver,
)
from lerobot_play.envs.playroom.solvers.rotating import RotateLeftSolver, RotateRightSolver
from lerobot_play.envs.playroom.solvers.shelf import PullOutOfShelfSolver, PutIntoShelfSolver

_ALL: tuple[type[ScriptedSolver], ...] = (
    GraspLiftSolver,
    GraspUprightSolver,
    GraspFlatSolver,
    OpenDrawerSolver,
    CloseDrawerSolver,
    OpenSlidingSolver,
    CloseSlidingSolver,
    KnockSolver,
    SweepSolver,
    PushRedSolver,
    PushGreenSolver,
    PushBlueSolver,
    PutIntoShelfSolver,
    PullOutOfShelfSolver,
    RotateLeftSolver,
    RotateRightSolver,
    SweepLeftSolver,
    SweepRightSolver,
)

SOLVERS: dict[str, type[ScriptedSolver]] = {cls.task: cls for cls in _ALL}
"""Task name -> solver class (construct with ``cls(params, rng)`` or use :func:`make_solver`)."""


def make_solver(task: str, rng: np.random.Generator | None = None, **params) -> ScriptedSolver:
    """A solver for ``task``: default parameters, or drawn from ``rng`` when given; ``params`` override.

    Raises:
        ValueError: for an unknown task or parameter name (listing the valid ones).
    """
    if task not in SOLVERS:
        raise ValueError(f"task: no solver for {task!r}; expected one of {sorted(SOLVERS)}")
    cls = SOLVERS[task]
    names = {f.name for f in dataclasses.fields(cls.Params)}
    unknown = sorted(set(params) - names)
    if unknown:
        raise ValueError(f"params: unknown {unknown} for task {task!r}; expected a subset of {sorted(names)}")
    base = cls.Params.sample(rng) if rng is not None else cls.Params()
    return cls(dataclasses.replace(base, **params), rng=rng)


__all__ = ["SOLVERS", "ScriptedSolver", "SolverParams", "make_solver", "scene_from_obs"]
