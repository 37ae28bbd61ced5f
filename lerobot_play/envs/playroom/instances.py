"""TaskInstance: one saved start state of a task (full physics state, incl. lights) and its goal.

A suite of held-out instances (``suite.py``, owned by the solvers/evaluation side) is a list of these;
``PlayroomEnv.reset(options={"instance": inst})`` restores ``inst.physics_state`` exactly and exposes
``inst.goal`` as the ``goal`` observation.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lerobot_play.datasets.features import FULL_STATE_DIM


@dataclass(frozen=True, kw_only=True, eq=False)
class TaskInstance:
    """A start state and goal of one task.

    Attributes:
        task: task name (one of ``tasks.TASK_NAMES``).
        physics_state: ``PlayroomPhysics.get_state()`` at the start (mjSTATE_INTEGRATION, float64).
        goal: 19-D goal state (robot 8 + environment 11), e.g. the last frame of a successful demo.
        predicate_version: ``tasks.PREDICATE_VERSION`` the instance was generated and checked with.
        meta: free-form provenance (seed, solver, ...), JSON-serialisable.
    """

    task: str
    physics_state: np.ndarray
    goal: np.ndarray
    predicate_version: str
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        state = np.asarray(self.physics_state, dtype=np.float64)
        goal = np.asarray(self.goal, dtype=np.float64)
        if state.ndim != 1 or not np.isfinite(state).all():
            raise ValueError(f"physics_state: expected a finite 1-D vector, got shape {state.shape}")
        if goal.shape != (FULL_STATE_DIM,) or not np.isfinite(goal).all():
            raise ValueError(f"goal: expected {FULL_STATE_DIM} finite values, got shape {goal.shape}")
        object.__setattr__(self, "physics_state", state)
        object.__setattr__(self, "goal", goal)

    def to_dict(self) -> dict:
        """JSON-friendly form (lists of floats)."""
        return {
            "task": self.task,
            "physics_state": self.physics_state.tolist(),
            "goal": self.goal.tolist(),
            "predicate_version": self.predicate_version,
            "meta": dict(self.meta),
        }

    @classmethod
    def from_dict(cls, d: dict) -> TaskInstance:
        """Inverse of :meth:`to_dict`."""
        return cls(
            task=d["task"],
            physics_state=np.asarray(d["physics_state"], dtype=np.float64),
            goal=np.asarray(d["goal"], dtype=np.float64),
            predicate_version=d["predicate_version"],
            meta=dict(d.get("meta", {})),
        )
