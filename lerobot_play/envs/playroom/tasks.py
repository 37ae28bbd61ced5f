"""The 18 Playroom tasks: success predicates on two snapshots and their start-state distributions.

Every predicate is a pure function ``(start: SceneState, now: SceneState) -> bool`` that reads only the
19-D state (never the lights), so a dataset window can be hindsight-labelled exactly with
:func:`achieved_tasks`. Predicates include their own preconditions on ``start`` (e.g. ``grasp_flat``
needs the block flat on the desk at the start), and each task's start sampler makes its predicate false.
Bump :data:`PREDICATE_VERSION` whenever a threshold or a definition changes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from lerobot_play.envs.playroom import layout, scenes
from lerobot_play.envs.playroom.state import SceneState

PREDICATE_VERSION = "playroom-predicates-v2"
"""Version of the task definitions below; stored with suites, datasets and results."""

# ---- thresholds (named, with units) ----------------------------------------------------------------------
DRAWER_CLOSED_MAX = 0.02  # m: drawer counts as closed below this opening
DRAWER_OPEN_MIN = 0.10  # m: drawer counts as open above this opening (travel 0.15)
DOOR_LEFT_MAX = 0.03  # m: door counts as fully left (closed) below this position
DOOR_RIGHT_MIN = 0.22  # m: door counts as fully right (open) above this position (travel 0.28)
LIFT_HEIGHT = 0.05  # m: block centre this far above its resting height counts as lifted
HOLD_DISTANCE = 0.05  # m: end-effector within this distance of the block centre
HOLD_FINGER_SUM = (0.035, 0.065)  # m: sum of the finger openings when closed on the 0.05 m block
FLAT_MAX_COS = 0.34  # |cos| of long axis vs. z below this = flat (within ~20 deg of horizontal)
UPRIGHT_MIN_COS = 0.94  # |cos| above this = standing upright (within ~20 deg of vertical)
KNOCKED_MAX_COS = 0.5  # |cos| below this = knocked over (tilted more than 60 deg from vertical)
ON_DESK_MAX_RISE = 0.02  # m: block centre at most this far above its resting height = resting on the desk
ROTATE_RANGE = (math.radians(60.0), math.radians(150.0))  # rad: yaw change counted as a ~90 deg turn
SWEEP_DISTANCE = 0.10  # m: sideways displacement of the block for sweep_left / sweep_right
SHELF_MARGIN = 0.02  # m: block centre this far outside the cubby's x/y footprint counts as pulled out
IN_DRAWER_MAX_Z = layout.DESK_HEIGHT - 0.04  # m: block centre below this (and over the tray) = in the drawer
GRASP_LIFT_MIN_Z = layout.BLOCK_FLAT_Z - 0.005  # m: block centre above this = out of the drawer

Predicate = Callable[[SceneState, SceneState], bool]
StartSampler = Callable[[np.random.Generator, object], None]


@dataclass(frozen=True, kw_only=True)
class Task:
    """One evaluation task.

    Attributes:
        name: snake_case id (CLI value, ``env.task``, dataset label, pytest id).
        description: one-line English success criterion (``env.task_description``).
        predicate: ``(start, now) -> bool``; success if it holds at any step of the episode.
        sample_start: draws a start scene into a :class:`PlayroomPhysics` (before settling).
    """

    name: str
    description: str
    predicate: Predicate
    sample_start: StartSampler


# ---- state families ----------------------------------------------------------------------------------
def _rest_z(s: SceneState) -> float:
    return layout.BLOCK_UPRIGHT_Z if s.block_long_axis_up() > 0.7 else layout.BLOCK_FLAT_Z


def _on_desk(s: SceneState) -> bool:
    x, y, z = s.block_pos.tolist()
    in_xy = layout.DESK_X[0] <= x <= layout.DESK_X[1] and layout.DESK_Y[0] <= y <= layout.DESK_Y[1]
    return bool(in_xy and layout.BLOCK_FLAT_Z - 0.01 <= z <= _rest_z(s) + ON_DESK_MAX_RISE)


def _flat(s: SceneState) -> bool:
    return s.block_long_axis_up() < FLAT_MAX_COS


def _upright(s: SceneState) -> bool:
    return s.block_long_axis_up() > UPRIGHT_MIN_COS


def _held(s: SceneState) -> bool:
    near = math.dist(s.ee_pos.tolist(), s.block_pos.tolist()) < HOLD_DISTANCE
    finger_sum = float(s.fingers[0]) + float(s.fingers[1])
    return near and HOLD_FINGER_SUM[0] <= finger_sum <= HOLD_FINGER_SUM[1]


def _lifted(start: SceneState, now: SceneState) -> bool:
    return float(now.block_pos[2]) > _rest_z(start) + LIFT_HEIGHT


def _in_drawer(s: SceneState) -> bool:
    x, y, z = s.block_pos.tolist()
    return block_in_drawer(x, y, z, s.drawer)


def block_in_drawer(x: float, y: float, z: float, drawer: float) -> bool:
    """Whether a block centred at (x, y, z) lies in the drawer tray, the drawer ``drawer`` m open."""
    x0, x1 = layout.DRAWER_INNER_X
    y_back = layout.DRAWER_INNER_Y_CLOSED[1] - drawer
    return bool(x0 <= x <= x1 and y <= y_back and layout.DRAWER_FLOOR_Z - 0.01 <= z <= IN_DRAWER_MAX_Z)


def _over_shelf(s: SceneState, margin: float = 0.0) -> bool:
    """Block centre within the cubby's x/y footprint grown by ``margin`` (at any height)."""
    x, y, _ = s.block_pos.tolist()
    (x0, x1), (y0, y1) = layout.SHELF_INNER_X, layout.SHELF_INNER_Y
    return bool(x0 - margin <= x <= x1 + margin and y0 - margin <= y <= y1 + margin)


def _in_shelf(s: SceneState, margin: float = 0.0) -> bool:
    z, z0 = float(s.block_pos[2]), layout.CABINET_TOP_Z
    return _over_shelf(s, margin) and z0 - margin <= z <= z0 + 2 * layout.BLOCK_HALF_SIZE[0] + margin


def _yaw_change(start: SceneState, now: SceneState) -> float:
    """Signed change (rad, wrapped to [-pi, pi)) of the heading of the block's long axis."""
    a, b = start.block_yaw_axis(), now.block_yaw_axis()
    return math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])


# ---- predicate families ----------------------------------------------------------------------------
def _joint_reaches(
    field: str, start_test: Callable[[float], bool], now_test: Callable[[float], bool]
) -> Predicate:
    def predicate(start: SceneState, now: SceneState) -> bool:
        return start_test(getattr(start, field)) and now_test(getattr(now, field))

    return predicate


def _button_pressed(index: int) -> Predicate:
    def predicate(start: SceneState, now: SceneState) -> bool:
        pressed = layout.BUTTON_PRESS_DEPTH
        return float(start.buttons[index]) < pressed and float(now.buttons[index]) > pressed

    return predicate


def _grasped(start_test: Callable[[SceneState], bool]) -> Predicate:
    def predicate(start: SceneState, now: SceneState) -> bool:
        return start_test(start) and _lifted(start, now) and _held(now)

    return predicate


def _grasp_lift(start: SceneState, now: SceneState) -> bool:
    return _in_drawer(start) and float(now.block_pos[2]) > GRASP_LIFT_MIN_Z


def _knock(start: SceneState, now: SceneState) -> bool:
    return (
        _upright(start) and _on_desk(start) and now.block_long_axis_up() < KNOCKED_MAX_COS and not _held(now)
    )


def _sweep(start: SceneState, now: SceneState) -> bool:
    return _on_desk(start) and not _held(start) and _in_drawer(now) and not _held(now)


def _put_into_shelf(start: SceneState, now: SceneState) -> bool:
    return not _in_shelf(start, margin=SHELF_MARGIN) and _in_shelf(now)


def _pull_out_of_shelf(start: SceneState, now: SceneState) -> bool:
    return _in_shelf(start) and not _over_shelf(now, margin=SHELF_MARGIN)  # lifting straight up is not out


def _rotated(sign: float) -> Predicate:
    def predicate(start: SceneState, now: SceneState) -> bool:
        if not (_flat(start) and _on_desk(start) and _flat(now) and _on_desk(now)) or _held(now):
            return False
        turn = sign * _yaw_change(start, now)
        return ROTATE_RANGE[0] <= turn <= ROTATE_RANGE[1]

    return predicate


def _swept_sideways(sign: float) -> Predicate:
    def predicate(start: SceneState, now: SceneState) -> bool:
        if not (_on_desk(start) and _on_desk(now)) or _held(now):
            return False
        dx = float(now.block_pos[0]) - float(start.block_pos[0])
        dy = float(now.block_pos[1]) - float(start.block_pos[1])
        return sign * dy > SWEEP_DISTANCE and abs(dx) < abs(dy)

    return predicate


# ---- start distributions -------------------------------------------------------------------------------
def _start(
    block: str = "flat",
    door: tuple[float, float] = (0.0, layout.DOOR_TRAVEL),
    drawer: tuple[float, float] = (0.0, layout.DRAWER_TRAVEL),
    y_range: tuple[float, float] = layout.BLOCK_PLAY_Y,
) -> StartSampler:
    """A start sampler: random fixtures in the ranges, lights, block placement, arm near home."""

    def sample(rng: np.random.Generator, physics) -> None:
        physics.reset_home()
        scenes.randomize_fixtures(rng, physics, door=door, drawer=drawer)
        scenes.randomize_lights(rng, physics)
        if block == "drawer":
            scenes.place_block_in_drawer(rng, physics)
        elif block == "shelf":
            scenes.place_block_in_shelf(rng, physics)
        elif block == "sweep":  # flat near the right desk edge, in front of the open drawer
            x0, x1 = layout.DRAWER_INNER_X
            scenes.place_block_on_desk(
                rng,
                physics,
                x_range=(x0 + 0.06, x1 - 0.06),
                y_range=(-0.26, -0.16),
                yaw=float(rng.uniform(-0.3, 0.3)),
            )
        else:
            upright = block == "upright" or (block == "any" and rng.uniform() < 0.3)
            scenes.place_block_on_desk(rng, physics, upright=upright, y_range=y_range)
        scenes.arm_home_with_noise(rng, physics)

    return sample


_CLOSED_DRAWER = (0.0, 0.005)
_OPEN_DRAWER = (DRAWER_OPEN_MIN + 0.01, layout.DRAWER_TRAVEL)
_LEFT_DOOR = (0.0, 0.02)
_RIGHT_DOOR = (DOOR_RIGHT_MIN + 0.02, layout.DOOR_TRAVEL)
_SWEEP_DRAWER = (0.12, layout.DRAWER_TRAVEL)

TASKS: tuple[Task, ...] = (
    Task(
        name="grasp_lift",
        description="take the block out of the drawer: its centre rises above the desk top",
        predicate=_grasp_lift,
        sample_start=_start(block="drawer"),
    ),
    Task(
        name="grasp_upright",
        description="grasp the standing block and lift it 5 cm",
        predicate=_grasped(lambda s: _upright(s) and _on_desk(s)),
        sample_start=_start(block="upright"),
    ),
    Task(
        name="grasp_flat",
        description="grasp the block lying flat and lift it 5 cm",
        predicate=_grasped(lambda s: _flat(s) and _on_desk(s)),
        sample_start=_start(block="flat"),
    ),
    Task(
        name="open_drawer",
        description="open the closed drawer by at least 10 cm",
        predicate=_joint_reaches("drawer", lambda q: q < DRAWER_CLOSED_MAX, lambda q: q > DRAWER_OPEN_MIN),
        sample_start=_start(block="any", drawer=_CLOSED_DRAWER),
    ),
    Task(
        name="close_drawer",
        description="close the open drawer to under 2 cm",
        predicate=_joint_reaches("drawer", lambda q: q > DRAWER_OPEN_MIN, lambda q: q < DRAWER_CLOSED_MAX),
        sample_start=_start(block="any", drawer=_OPEN_DRAWER),
    ),
    Task(
        name="open_sliding",
        description="slide the door fully right (past 22 of its 28 cm)",
        predicate=_joint_reaches("door", lambda q: q < DOOR_LEFT_MAX, lambda q: q > DOOR_RIGHT_MIN),
        sample_start=_start(block="any", door=_LEFT_DOOR),
    ),
    Task(
        name="close_sliding",
        description="slide the door fully left (under 3 cm)",
        predicate=_joint_reaches("door", lambda q: q > DOOR_RIGHT_MIN, lambda q: q < DOOR_LEFT_MAX),
        sample_start=_start(block="any", door=_RIGHT_DOOR),
    ),
    Task(
        name="knock",
        description="knock the standing block over (tilted more than 60 degrees), without holding it",
        predicate=_knock,
        sample_start=_start(block="upright"),
    ),
    Task(
        name="sweep",
        description="push the block off the desk into the open drawer, without carrying it",
        predicate=_sweep,
        sample_start=_start(block="sweep", drawer=_SWEEP_DRAWER),
    ),
    Task(
        name="push_red",
        description="press the red button past its press depth",
        predicate=_button_pressed(0),
        sample_start=_start(block="any"),
    ),
    Task(
        name="push_green",
        description="press the green button past its press depth",
        predicate=_button_pressed(1),
        sample_start=_start(block="any"),
    ),
    Task(
        name="push_blue",
        description="press the blue button past its press depth",
        predicate=_button_pressed(2),
        sample_start=_start(block="any"),
    ),
    Task(
        name="put_into_shelf",
        description="put the block into the shelf cubby on the cabinet",
        predicate=_put_into_shelf,
        sample_start=_start(block="flat"),
    ),
    Task(
        name="pull_out_of_shelf",
        description="take the block out of the shelf cubby (its centre 2 cm outside the cubby's footprint)",
        predicate=_pull_out_of_shelf,
        sample_start=_start(block="shelf"),
    ),
    Task(
        name="rotate_left",
        description="turn the flat block 60-150 degrees counter-clockwise on the desk, then let go",
        predicate=_rotated(+1.0),
        sample_start=_start(block="flat"),
    ),
    Task(
        name="rotate_right",
        description="turn the flat block 60-150 degrees clockwise on the desk, then let go",
        predicate=_rotated(-1.0),
        sample_start=_start(block="flat"),
    ),
    Task(
        name="sweep_left",
        description="push or roll the block at least 10 cm to the left (+y) on the desk, without carrying it",
        predicate=_swept_sideways(+1.0),
        sample_start=_start(block="flat", y_range=(-0.20, 0.10)),
    ),
    Task(
        name="sweep_right",
        description="push or roll the block at least 10 cm to the right (-y) on the desk, without carrying it",
        predicate=_swept_sideways(-1.0),
        sample_start=_start(block="flat", y_range=(-0.10, 0.20)),
    ),
)

TASK_NAMES: tuple[str, ...] = tuple(t.name for t in TASKS)
_BY_NAME = {t.name: t for t in TASKS}


def get_task(name: str) -> Task:
    """The task called ``name``.

    Raises:
        ValueError: naming the unknown task and listing the valid ones.
    """
    try:
        return _BY_NAME[name]
    except KeyError:
        raise ValueError(f"task: unknown task {name!r}; expected one of {list(TASK_NAMES)}") from None


def achieved_tasks(start: SceneState, now: SceneState) -> list[str]:
    """Names of the tasks whose predicate holds between ``start`` and ``now`` (in TASKS order)."""
    return [t.name for t in TASKS if t.predicate(start, now)]
