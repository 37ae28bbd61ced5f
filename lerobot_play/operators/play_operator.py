"""The scripted stochastic "human" play operator.

:class:`PlayOperator` chains behaviours chosen at random, without resets: attempts at the Playroom tasks
(:mod:`.attempts`, driving the canonical task solvers), non-task moves of the held block (:mod:`.skills`)
and free play (:mod:`.free_play`), with choice weights that depend on the scene (you can only close an open
drawer, only put into the shelf what you hold) and, since v6, on how often each task has been seen so far (the
rarely seen ones first: :meth:`PlayOperator.curiosity`). Some attempts are abandoned part way
and retried, as in human play. Between behaviours (v7) it sometimes goes back to the rest pose and pauses, or
tidies the scene up (:mod:`.interludes`, ``REST_PROB``, ``TIDY_PROB``). It sees only the 19-D observation and
emits 8-D delta actions through the same interface (and bounds) as a policy. The same seed gives the same actions for the same observations.

Usage::

    op = PlayOperator(seed=0)
    op.reset(agent_pos, environment_state)
    action = op.act(agent_pos, environment_state)   # every step; op.new_behaviour marks boundaries

``on_behaviour_end`` (a callable taking a :class:`BehaviourEnd`) sees every behaviour as it ends: what
ran, which tasks it achieved, how long it took against its budget, the scene at its end. It observes only:
the operator acts the same with or without it.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.solvers.common import holding
from lerobot_play.envs.playroom.solvers.motion import Mover
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.tasks import TASK_NAMES, achieved_tasks
from lerobot_play.operators import free_play as fp
from lerobot_play.operators import interludes as il
from lerobot_play.operators import skills as sk
from lerobot_play.operators.attempts import TREMOR_RANGE, attempt

PRODUCER = "play_operator/v7"
"""Producer id stored with every frame this operator records."""

ABANDON_PROB = 0.08
"""Chance that a task attempt is abandoned part way (a partial attempt)."""
RETRY_PROB = 0.6
"""Chance that an abandoned attempt is retried right away (one stopped part way on purpose, not one that ran
out of time: that is a failure, and failures make a behaviour less likely, see ``FAILURE_DISCOUNT``)."""
FAILURE_DISCOUNT = 0.35
"""Choice-weight factor per consecutive failed attempt of a behaviour (frustration: try something else)."""
SUCCESS_CHECK_STEPS = 4
"""Steps between checks whether the attempt in progress has achieved a task (transients such as a
button press count)."""
STAND_UP_WEIGHT = 5.0
"""Choice weight of standing a held lying block on its end: the only way to grasp_upright and knock, and it
succeeds about one time in three, hence twice the weight of the other things to do with a held block (v4)."""
CURIOSITY_RANGE = (0.25, 4.0)
"""Bounds of the curiosity factor on a task's choice weight (v6): ``((1 + mean) / (1 + n)) ** 2``, where ``n``
is how often the operator has seen the task happen so far (in any behaviour, since its creation: scene resets
do not clear it) and ``mean`` the same over all 18 tasks. A person tires of pushing the same button and goes
for what they have rarely done; the factor is 1 while all counts are equal. Measured over seeds 0-3 x 32 min
(docs/play_data.md, clip-only IK): the square evens the tasks out more than the plain ratio (rarest task 5-10
vs 6-8)."""
ENABLES = {
    "stand_up": ("grasp_upright", "knock"),
    "place_near_drawer": ("sweep",),
    "drop_into_drawer": ("grasp_lift",),
    "put_into_shelf": ("pull_out_of_shelf",),
}
"""The tasks a behaviour sets up (v6): its curiosity factor is the largest of its own and theirs, so the
operator also goes for the moves that make a rarely seen task possible (a standing block for knock)."""
REST_PROB = 0.25
"""Chance (v7) that, when a behaviour ends with the hand free, the next one is a return to the rest pose
(``interludes.rest``: home, wrist level, fingers 3-4 cm open, a 0.5-3 s pause). Not after a rest, nor in place
of a retry. Measured over 10 min at seeds 0-3 (docs/experiments/2026-12-22-operator-rests.md): 27-36 % of the task
attempts then start at home, where the neutral evaluation suite starts every task (v6: 1-2 %, the first
attempts after a scene reset), for 8 % fewer task events per minute (9.05 vs 9.89); 0.12 gave 11-18 %, and
0.4 gave 34-43 % for 25 % fewer events."""
TIDY_PROB = 0.08
"""Chance (v7) that, when a behaviour ends with the hand free and no rest was drawn, the next one tidies
something up, if the scene has anything to tidy (``interludes.untidy``: an open drawer or door, a block in
the shelf, the drawer or at the edge of the desk)."""
MAX_BEHAVIOUR_S = 10.0
"""A behaviour that runs longer than this is cut off (s)."""
_FPS = F.FPS
FREE_TREMOR = float(np.mean(TREMOR_RANGE))
"""Positional tremor of the operator's own moves (m per step); task attempts draw theirs per attempt."""


@dataclass
class OperatorContext:
    """What a behaviour sees: the motor system (the mirror of the controller's targets), the operator's RNG
    and the latest scene snapshot."""

    mover: Mover
    rng: np.random.Generator
    followers: list[Mover] = field(default_factory=list)
    """Other movers that mirror the same controller while the behaviour runs (a task solver's own)."""
    _scene: SceneState | None = field(default=None, init=False, repr=False)

    @property
    def scene(self) -> SceneState:
        """The latest scene snapshot (set by the operator's ``reset`` and ``act``)."""
        if self._scene is None:
            raise RuntimeError("OperatorContext.scene: no scene yet; call PlayOperator.reset(...) first")
        return self._scene

    @scene.setter
    def scene(self, scene: SceneState) -> None:
        self._scene = scene


Behaviour = Callable[[OperatorContext], Iterator[np.ndarray]]


@dataclass(frozen=True)
class BehaviourEnd:
    """One finished behaviour, as :attr:`PlayOperator.on_behaviour_end` receives it.

    Attributes:
        name: the behaviour (a task, a free-play or skill behaviour, ``rest``, ``tidy_*``).
        is_task: whether it was an attempt at a Playroom task.
        achieved: the tasks achieved from its start to its end (any task, not only the attempted one).
        steps: control steps it ran.
        budget: its step budget; ``steps > budget`` means it was cut off there.
        abandoned: whether it ended as a chosen early stop (a partial attempt, maybe retried).
        scene: the scene at its end.
    """

    name: str
    is_task: bool
    achieved: frozenset[str]
    steps: int
    budget: int
    abandoned: bool
    scene: SceneState

    @property
    def at_budget(self) -> bool:
        """Whether it ran out of its step budget."""
        return self.steps > self.budget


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
        on_behaviour_end: see the attribute.
    """

    seed: int = 0
    free_play_weight: float = 1.0
    on_behaviour_end: Callable[[BehaviourEnd], None] | None = field(default=None, repr=False, compare=False)
    """Called with a :class:`BehaviourEnd` as each behaviour ends (observation only; None: not called)."""
    behaviour: str = "idle"
    """The name of the behaviour in progress: a task, a free-play or skill behaviour, ``rest``, ``tidy_*``,
    or ``idle`` before the first one (and after a reset)."""
    attempt_index: int = -1
    """How many behaviours this operator has started, minus one: the index of the one in progress."""
    started: Counter = field(default_factory=Counter)
    seen: Counter = field(default_factory=Counter)
    """How often each task has happened during a behaviour so far (what curiosity is measured against)."""
    _gen: Iterator[np.ndarray] | None = None
    _steps_in_behaviour: int = 0
    _budget: int = 0
    _abandoning: bool = False
    _retry: _Option | None = None
    _last: _Option | None = None
    _fails: Counter = field(default_factory=Counter)
    _behaviour_start: SceneState | None = None
    _seen_now: set = field(default_factory=set)
    """The tasks achieved so far in the behaviour in progress (checked every ``SUCCESS_CHECK_STEPS`` steps)."""

    def __post_init__(self) -> None:
        self.rng = np.random.default_rng(self.seed)
        self.ctx = OperatorContext(mover=Mover(self.rng, tremor=FREE_TREMOR), rng=self.rng)

    # ------------------------------------------------------------------ public API
    def reset(self, agent_pos: np.ndarray, environment_state: np.ndarray) -> None:
        """Start from a (new) scene: targets follow the actual pose, no behaviour in progress."""
        self.ctx.scene = SceneState.from_observation(agent_pos, environment_state)
        self.ctx.mover.sync(agent_pos, reset=True)
        self.ctx.followers.clear()
        self._gen, self._retry, self.behaviour = None, None, "idle"

    def sync_position_target(self, target: np.ndarray) -> None:
        """Set every mirror of the controller's Cartesian position target to ``target`` (m, world frame).

        For execution noise (DART): the recorder executes a perturbed action, reads the controller's true
        target and hands it here, so the next action corrects the perturbation instead of ignoring it.
        """
        target = np.array(target, dtype=np.float64)
        if target.shape != (3,) or not np.isfinite(target).all():
            raise ValueError(f"target: expected 3 finite values (m), got {target!r}")
        for mover in (self.ctx.mover, *self.ctx.followers):
            mover.target = target.copy()

    @property
    def new_behaviour(self) -> bool:
        """True when the last action was the first of a new behaviour: a natural place to cut an episode."""
        return self._steps_in_behaviour == 1

    def act(self, agent_pos: np.ndarray, environment_state: np.ndarray) -> np.ndarray:
        """The 8-D action for this step (float32, within the action bounds)."""
        self.ctx.scene = SceneState.from_observation(agent_pos, environment_state)
        self.ctx.mover.sync(agent_pos)
        for _ in range(3):  # a behaviour may end without acting; pick another (never loops for long)
            if self._gen is None:
                self._start(self._choose())
            action = self._next()
            if action is not None:
                return action
        return self.ctx.mover.idle()

    # ------------------------------------------------------------------ internals
    @property
    def _succeeded(self) -> bool:
        """Whether the behaviour in progress has achieved a task yet."""
        return bool(self._seen_now)

    def _next(self) -> np.ndarray | None:
        gen, last, start = self._gen, self._last, self._behaviour_start
        if gen is None or last is None or start is None:
            raise RuntimeError("PlayOperator._next: no behaviour in progress (_start starts one)")
        self._steps_in_behaviour += 1
        if last.is_task and not self._succeeded and self._steps_in_behaviour % SUCCESS_CHECK_STEPS == 0:
            self._seen_now.update(achieved_tasks(start, self.ctx.scene))
        if self._steps_in_behaviour > self._budget:
            # a chosen early stop is a partial attempt (maybe retried); running out of time is a failure
            self._finish(abandoned=self._abandoning)
            return None
        try:
            return next(gen)
        except StopIteration:
            self._finish(abandoned=False)
            return None

    def _start(self, option: _Option) -> None:
        self.behaviour = option.name
        self.attempt_index += 1
        self.started[option.name] += 1
        self._last = option
        self.ctx.followers.clear()
        self.ctx.mover.resync_yaw()  # v5: plan turns from where the hand's target really points
        self._gen = option.make(self.ctx)
        self._behaviour_start = self.ctx.scene
        self._seen_now = set()
        self._steps_in_behaviour = 0
        full = int(MAX_BEHAVIOUR_S * _FPS)
        abandon = option.is_task and self.rng.random() < ABANDON_PROB
        self._budget = int(self.rng.integers(20, 120)) if abandon else full
        self._abandoning = abandon

    def _finish(self, abandoned: bool) -> None:
        self._gen = None
        if self._behaviour_start is None:
            raise RuntimeError("PlayOperator._finish: no behaviour in progress (_start starts one)")
        done = self._seen_now.union(achieved_tasks(self._behaviour_start, self.ctx.scene))
        if self.on_behaviour_end is not None and self._last is not None:
            last = self._last
            end = BehaviourEnd(
                last.name,
                last.is_task,
                frozenset(done),
                self._steps_in_behaviour,
                self._budget,
                abandoned,
                self.ctx.scene,
            )
            self.on_behaviour_end(end)
        self.seen.update(done)
        if self._last is not None and self._last.is_task:
            if done:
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
        interlude = self._interlude()
        if interlude is not None:
            return interlude
        options = [o for o in self._options() if o.weight > 0]
        weights = np.array(
            [o.weight * FAILURE_DISCOUNT ** self._fails[o.name] * self.curiosity(o) for o in options]
        )
        return options[int(self.rng.choice(len(options), p=weights / weights.sum()))]

    def _interlude(self) -> _Option | None:
        """A rest or a tidy-up between two behaviours (v7), or None: go on playing."""
        s = self.ctx.scene
        if self._last is None or self._last.name == il.REST or holding(s):
            return None
        u = self.rng.random()
        if u < REST_PROB:
            return None if il.near_home(s.ee_pos, 0.02) else _Option(il.REST, il.rest, 1.0, is_task=False)
        things = il.untidy(s)
        if things and u < REST_PROB + TIDY_PROB:
            what = things[int(self.rng.integers(len(things)))]
            return _Option(il.TIDY_PREFIX + what, il.tidy(what), 1.0, is_task=False)
        return None

    def curiosity(self, option: _Option) -> float:
        """The curiosity factor on ``option``'s choice weight (see ``CURIOSITY_RANGE``; 1 for free play)."""
        tasks = (option.name,) * option.is_task + ENABLES.get(option.name, ())
        if not tasks:
            return 1.0
        mean = sum(self.seen.values()) / len(TASK_NAMES)
        lo, hi = CURIOSITY_RANGE
        return max(min(max(((1.0 + mean) / (1.0 + self.seen[t])) ** 2, lo), hi) for t in tasks)

    def _options(self) -> list[_Option]:
        s = self.ctx.scene
        free = self.free_play_weight
        if holding(s) and not _in_drawer(s):  # fingers shut on a block still in the drawer: a failed lift
            return [
                _Option("place_on_desk", sk.place_on_desk, 1.5, is_task=False),
                _Option(
                    "place_near_drawer",
                    lambda c: sk.place_on_desk(c, near_drawer=True),
                    0.8 + 2.0 * (s.drawer > 0.11),
                    is_task=False,
                ),
                _task("put_into_shelf", 2.5 * (not _in_shelf(s))),
                _Option("drop_into_drawer", sk.drop_into_drawer, 2.5 * (s.drawer > 0.1), is_task=False),
                _Option(
                    "stand_up", sk.stand_up, STAND_UP_WEIGHT * (s.block_long_axis_up() < 0.3), is_task=False
                ),
                _Option("wave_block", fp.wave_block, 0.6 * free, is_task=False),
            ]
        on_desk = _on_desk(s)
        upright = s.block_long_axis_up() > 0.7
        lying = on_desk and not upright
        return [
            _task("push_red", 1.0),
            _task("push_green", 1.0),
            _task("push_blue", 1.0),
            _task("open_drawer", 2.0 * (s.drawer < 0.08) + 0.2),
            _task("close_drawer", 1.5 * (s.drawer > 0.03)),
            _task("open_sliding", 1.5 * (s.door < 0.15) + 0.2),
            _task("close_sliding", 1.5 * (s.door > 0.1)),
            _task("grasp_flat", 2.0 * lying),
            _task("grasp_upright", 4.0 * (on_desk and upright)),
            _task("grasp_lift", 4.0 * (_in_drawer(s) and s.drawer > 0.1 and _graspable_in_drawer(s))),
            _task("pull_out_of_shelf", 4.0 * _in_shelf(s)),
            _task("rotate_left", 1.5 * lying),
            _task("rotate_right", 1.5 * lying),
            _task("sweep_left", 1.3 * (on_desk and s.block_pos[1] < 0.15) * (0.3 if upright else 1.0)),
            _task("sweep_right", 1.3 * (on_desk and s.block_pos[1] > -0.2) * (0.3 if upright else 1.0)),
            _task("sweep", 5.0 * (on_desk and _sweepable(s))),
            _task("knock", 3.5 * (on_desk and upright)),
            _Option("reach_random", fp.reach_random, 1.2 * free, is_task=False),
            _Option("hover", fp.hover, 0.6 * free, is_task=False),
            _Option("fiddle_gripper", fp.fiddle_gripper, 0.5 * free, is_task=False),
            _Option("pause", fp.pause, 0.5 * free, is_task=False),
            _Option("nudge_block", fp.nudge_block, 0.6 * free * lying, is_task=False),
        ]


def _task(name: str, weight: float) -> _Option:
    """An attempt at the task ``name`` with its solver."""
    return _Option(name, attempt(name), weight)


def _on_desk(s: SceneState) -> bool:
    x, y, z = s.block_pos
    return z < layout.BLOCK_UPRIGHT_Z + 0.02 and z > 0.0 and 0.12 < x < 0.55 and layout.DESK_Y[0] < y < 0.3


def _in_shelf(s: SceneState) -> bool:
    x, y, z = s.block_pos
    return z > layout.CABINET_TOP_Z - 0.01 and layout.SHELF_INNER_X[0] - 0.02 < x < layout.SHELF_INNER_X[1]


def _in_drawer(s: SceneState) -> bool:
    return s.block_pos[2] < -0.02


def _graspable_in_drawer(s: SceneState) -> bool:
    """The grasp_lift solver takes a lying block out of the open drawer at any heading (measured: 10/10 with
    the long axis along x, 8/10 along y), and a standing one (8/8, v5: a block standing in the drawer jams
    it part-closed, and without a way to lift it out the drawer tasks became a sink of failed attempts)."""
    up = s.block_long_axis_up()
    return up < 0.3 or up > 0.7


def _sweepable(s: SceneState) -> bool:
    x0, x1 = layout.DRAWER_INNER_X
    return s.drawer > 0.11 and x0 + 0.03 < s.block_pos[0] < x1 - 0.03 and s.block_pos[1] < 0.0
