"""The scripted stochastic "human" play operator.

:class:`PlayOperator` chains behaviours chosen at random, without resets: attempts at the Playroom tasks
(:mod:`.skills`) and free play (:mod:`.free_play`), with choice weights that depend on the scene (you can
only close an open drawer, only put into the shelf what you hold). Some attempts are abandoned part way
and retried, as in human play. It sees only the 19-D observation and emits 8-D delta actions through the
same interface (and bounds) as a policy. The same seed gives the same actions for the same observations.

Usage::

    op = PlayOperator(seed=0)
    op.reset(agent_pos, environment_state)
    action = op.act(agent_pos, environment_state)   # every step; op.new_behaviour marks boundaries
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np

from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.tasks import achieved_tasks
from lerobot_play.operators import free_play as fp
from lerobot_play.operators import skills as sk
from lerobot_play.operators.motion import Hand
from lerobot_play.operators.solver_skills import solver_skill

PRODUCER = "play_operator/v1"
"""Producer id stored with every frame this operator records."""

ABANDON_PROB = 0.08
"""Chance that a task attempt is abandoned part way (a partial attempt)."""
RETRY_PROB = 0.6
"""Chance that an abandoned attempt is retried right away."""
FAILURE_DISCOUNT = 0.35
"""Choice-weight factor per consecutive failed attempt of a behaviour (frustration: try something else)."""
SUCCESS_CHECK_STEPS = 4
"""Steps between checks whether the attempt in progress has achieved a task (transients such as a
button press count)."""
MAX_BEHAVIOUR_S = 10.0
"""A behaviour that runs longer than this is cut off (s)."""
_FPS = 30
SOLVER_TASKS = frozenset(
    {"push_red", "push_green", "push_blue", "open_drawer", "close_drawer", "open_sliding", "close_sliding",
     "rotate_left", "rotate_right", "sweep_left", "sweep_right", "knock"}
)  # fmt: skip
"""Operator behaviours named like a task whose solver can start from any scene that allows the task."""


@dataclass
class OperatorContext:
    """What a behaviour sees: the hand (motor system), the operator's RNG and the latest scene snapshot."""

    hand: Hand
    rng: np.random.Generator
    scene: SceneState | None = None


Behaviour = Callable[[OperatorContext], Iterator[np.ndarray]]


@dataclass
class _Option:
    name: str
    make: Behaviour
    weight: float
    is_task: bool = True


@dataclass
class PlayOperator:
    """Seeded stochastic play operator.

    Args:
        seed: the random seed (behaviour choice, parameters, tremor).
        free_play_weight: multiplier on the weights of free (non-task) behaviours.
        solver_share: fraction of task attempts (of tasks with the same name as a Playroom task) made by the
            team's scripted solvers instead of the operator's own skills.
    """

    seed: int = 0
    free_play_weight: float = 1.0
    solver_share: float = 0.5
    behaviour: str = "idle"
    started: Counter = field(default_factory=Counter)
    _gen: Iterator[np.ndarray] | None = None
    _steps_in_behaviour: int = 0
    _budget: int = 0
    _retry: _Option | None = None
    _last: _Option | None = None
    _fails: Counter = field(default_factory=Counter)
    _behaviour_start: SceneState | None = None
    _succeeded: bool = False

    def __post_init__(self) -> None:
        self.rng = np.random.default_rng(self.seed)
        self.ctx = OperatorContext(hand=Hand(self.rng), rng=self.rng)

    # ------------------------------------------------------------------ public API
    def reset(self, agent_pos: np.ndarray, environment_state: np.ndarray) -> None:
        """Start from a (new) scene: targets follow the actual pose, no behaviour in progress."""
        self.ctx.scene = SceneState.from_observation(agent_pos, environment_state)
        self.ctx.hand.sync(agent_pos, reset=True)
        self._gen, self._retry, self.behaviour = None, None, "idle"

    @property
    def new_behaviour(self) -> bool:
        """True when the last action was the first of a new behaviour: a natural place to cut an episode."""
        return self._steps_in_behaviour == 1

    def act(self, agent_pos: np.ndarray, environment_state: np.ndarray) -> np.ndarray:
        """The 8-D action for this step (float32, within the action bounds)."""
        self.ctx.scene = SceneState.from_observation(agent_pos, environment_state)
        self.ctx.hand.sync(agent_pos)
        for _ in range(3):  # a behaviour may end without acting; pick another (never loops for long)
            if self._gen is None:
                self._start(self._choose())
            action = self._next()
            if action is not None:
                return action
        return next(self.ctx.hand.hold(1.0 / _FPS))

    # ------------------------------------------------------------------ internals
    def _next(self) -> np.ndarray | None:
        self._steps_in_behaviour += 1
        if self._last.is_task and not self._succeeded and self._steps_in_behaviour % SUCCESS_CHECK_STEPS == 0:
            self._succeeded = bool(achieved_tasks(self._behaviour_start, self.ctx.scene))
        if self._steps_in_behaviour > self._budget:
            self._finish(abandoned=True)
            return None
        try:
            return next(self._gen)
        except StopIteration:
            self._finish(abandoned=False)
            return None

    def _start(self, option: _Option) -> None:
        self.behaviour = option.name
        self.started[option.name] += 1
        self._last = option
        self._gen = option.make(self.ctx)
        self._behaviour_start = self.ctx.scene
        self._succeeded = False
        self._steps_in_behaviour = 0
        full = int(MAX_BEHAVIOUR_S * _FPS)
        abandon = option.is_task and self.rng.random() < ABANDON_PROB
        self._budget = int(self.rng.integers(20, 120)) if abandon else full

    def _finish(self, abandoned: bool) -> None:
        self._gen = None
        if self._last is not None and self._last.is_task:
            if self._succeeded or achieved_tasks(self._behaviour_start, self.ctx.scene):
                self._fails[self._last.name] = 0
                for name in self._fails:  # the scene changed: other failures are worth retrying sooner
                    self._fails[name] //= 2
            else:
                self._fails[self._last.name] += 1
        if abandoned and self._last is not None and self.rng.random() < RETRY_PROB:
            self._retry = self._last

    def _choose(self) -> _Option:
        if self._retry is not None:
            option, self._retry = self._retry, None
            return option
        options = [o for o in self._options() if o.weight > 0]
        weights = np.array([o.weight * FAILURE_DISCOUNT ** self._fails[o.name] for o in options])
        option = options[int(self.rng.choice(len(options), p=weights / weights.sum()))]
        if option.name in SOLVER_TASKS and self.rng.random() < self.solver_share:
            return _Option(f"solver_{option.name}", solver_skill(option.name), option.weight)
        return option

    def _options(self) -> list[_Option]:
        s, ctx = self.ctx.scene, self.ctx
        held = sk.holding(ctx)
        free = self.free_play_weight
        if held:
            return [
                _Option("place_on_desk", sk.place_on_desk, 1.5),
                _Option(
                    "place_near_drawer",
                    lambda c: sk.place_on_desk(c, near_drawer=True),
                    0.8 + 2.0 * (s.drawer > 0.11),
                ),
                _Option("put_into_shelf", sk.put_into_shelf, 2.5 * (not _in_shelf(s))),
                _Option("drop_into_drawer", sk.drop_into_drawer, 2.5 * (s.drawer > 0.1)),
                _Option("stand_up", sk.stand_up, 2.5 * (s.block_long_axis_up() < 0.3)),
                _Option("wave_block", fp.wave_block, 0.6 * free, is_task=False),
            ]
        on_desk = _on_desk(s)
        upright = s.block_long_axis_up() > 0.7
        reachable = on_desk or _in_shelf(s) or (_in_drawer(s) and s.drawer > 0.1 and _graspable_in_drawer(s))
        return [
            _Option("push_red", lambda c: sk.push_button(c, 0), 1.0),
            _Option("push_green", lambda c: sk.push_button(c, 1), 1.0),
            _Option("push_blue", lambda c: sk.push_button(c, 2), 1.0),
            _Option("open_drawer", sk.open_drawer, 2.0 * (s.drawer < 0.08) + 0.2),
            _Option("close_drawer", sk.close_drawer, 1.5 * (s.drawer > 0.03)),
            _Option("open_sliding", sk.open_sliding, 1.5 * (s.door < 0.15) + 0.2),
            _Option("close_sliding", sk.close_sliding, 1.5 * (s.door > 0.1)),
            _Option("grasp", sk.grasp, (2.0 if on_desk and not upright else 4.0) * reachable),
            _Option("rotate_left", lambda c: sk.rotate_block(c, 1.0), 1.5 * (on_desk and not upright)),
            _Option("rotate_right", lambda c: sk.rotate_block(c, -1.0), 1.5 * (on_desk and not upright)),
            _Option(
                "sweep_left",
                lambda c: sk.sweep_sideways(c, 1.0),
                1.3 * (on_desk and s.block_pos[1] < 0.15) * (0.3 if upright else 1.0),
            ),
            _Option(
                "sweep_right",
                lambda c: sk.sweep_sideways(c, -1.0),
                1.3 * (on_desk and s.block_pos[1] > -0.2) * (0.3 if upright else 1.0),
            ),
            _Option("sweep_into_drawer", sk.sweep_into_drawer, 5.0 * (on_desk and _sweepable(s))),
            _Option("knock", sk.knock_over, 3.5 * (on_desk and upright)),
            _Option("reach_random", fp.reach_random, 1.2 * free, is_task=False),
            _Option("hover", fp.hover, 0.6 * free, is_task=False),
            _Option("fiddle_gripper", fp.fiddle_gripper, 0.5 * free, is_task=False),
            _Option("pause", fp.pause, 0.5 * free, is_task=False),
            _Option("nudge_block", fp.nudge_block, 0.6 * free * on_desk * (not upright), is_task=False),
        ]


def _on_desk(s: SceneState) -> bool:
    x, y, z = s.block_pos
    return z < layout.BLOCK_UPRIGHT_Z + 0.02 and z > 0.0 and 0.12 < x < 0.55 and layout.DESK_Y[0] < y < 0.3


def _in_shelf(s: SceneState) -> bool:
    x, y, z = s.block_pos
    return z > layout.CABINET_TOP_Z - 0.01 and layout.SHELF_INNER_X[0] - 0.02 < x < layout.SHELF_INNER_X[1]


def _in_drawer(s: SceneState) -> bool:
    return s.block_pos[2] < -0.02


def _graspable_in_drawer(s: SceneState) -> bool:
    """In the drawer the palm only fits between the side walls with the fingers closing along x, so the
    block's long axis must lie roughly along y."""
    return abs(float(s.block_yaw_axis()[1])) > 0.7


def _sweepable(s: SceneState) -> bool:
    x0, x1 = layout.DRAWER_INNER_X
    return s.drawer > 0.11 and x0 + 0.03 < s.block_pos[0] < x1 - 0.03 and s.block_pos[1] < 0.0
