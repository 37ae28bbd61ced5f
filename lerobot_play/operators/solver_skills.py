"""Task attempts driven by the team's scripted solvers (``lerobot_play.envs.playroom.solvers``).

The operator mixes these with its own skills (:mod:`.skills`): two "styles" of doing the same task,
each with its own randomised parameters (``make_solver(task, rng=...)``). Only the public solver API is
used: ``make_solver``, ``reset(obs)``, ``act(obs)``, ``done``. Every solver action goes through
:meth:`~.motion.Hand.mirror`, so the operator's controller mirror stays exact across the hand-over.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from lerobot_play.operators.play_operator import OperatorContext

SOLVER_MAX_S = 9.0
"""A solver attempt is cut off after this long (s); the operator's behaviour cap also applies."""


def solver_skill(task: str) -> Callable[[OperatorContext], Iterator[np.ndarray]]:
    """A behaviour that attempts ``task`` with a freshly parameterised solver."""

    def skill(ctx: OperatorContext) -> Iterator[np.ndarray]:
        from lerobot_play.envs.playroom.solvers import make_solver

        solver = make_solver(task, rng=ctx.rng)
        solver.reset(ctx.scene)
        try:
            for _ in range(int(SOLVER_MAX_S * 30)):
                action = solver.act(ctx.scene)
                if solver.done:
                    return
                yield ctx.hand.mirror(action)
        finally:
            ctx.hand.resync_yaw()  # the solver turned the wrist as it liked: continue from there

    skill.__name__ = f"solver_{task}"
    return skill
