"""The 18 tasks: the registry, predicate families on hand-built states, and false-at-start sampling."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lerobot_play.envs.playroom import config, layout, tasks
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.tasks import TASKS, achieved_tasks, get_task

EXPECTED = [
    "grasp_lift",
    "grasp_upright",
    "grasp_flat",
    "open_drawer",
    "close_drawer",
    "open_sliding",
    "close_sliding",
    "knock",
    "sweep",
    "push_red",
    "push_green",
    "push_blue",
    "put_into_shelf",
    "pull_out_of_shelf",
    "rotate_left",
    "rotate_right",
    "sweep_left",
    "sweep_right",
]
START_SEEDS = (0, 1, 2)


def state(
    ee=(0.4, 0.0, 0.25),
    fingers=(0.04, 0.04),
    block=(0.35, 0.0, layout.BLOCK_FLAT_Z),
    block_euler=(0.0, 0.0, 0.0),
    door=0.0,
    drawer=0.0,
    buttons=(0.0, 0.0, 0.0),
) -> SceneState:
    v = np.r_[ee, 0.0, 0.0, 0.0, fingers, block, block_euler, door, drawer, buttons]
    return SceneState.from_vector(v)


UPRIGHT = (0.0, -math.pi / 2, 0.0)


def test_exactly_the_18_tasks_in_order_with_descriptions():
    assert [t.name for t in TASKS] == EXPECTED
    assert len(set(tasks.TASK_NAMES)) == 18
    assert config.TASK_NAMES == tasks.TASK_NAMES
    assert all(t.description and t.description[0].islower() for t in TASKS)
    assert tasks.PREDICATE_VERSION


def test_unknown_task_lists_valid_names():
    with pytest.raises(ValueError, match="grasp_lift"):
        get_task("fly")


def test_joint_families():
    closed, opened = state(drawer=0.0), state(drawer=0.12)
    assert achieved_tasks(closed, opened) == ["open_drawer"]
    assert achieved_tasks(opened, closed) == ["close_drawer"]
    assert not get_task("open_drawer").predicate(closed, state(drawer=0.09))
    left, right = state(door=0.0), state(door=0.25)
    assert achieved_tasks(left, right) == ["open_sliding"]
    assert achieved_tasks(right, left) == ["close_sliding"]


@pytest.mark.parametrize("index,name", [(0, "push_red"), (1, "push_green"), (2, "push_blue")])
def test_button_family(index, name):
    pressed = [0.0, 0.0, 0.0]
    pressed[index] = layout.BUTTON_PRESS_DEPTH + 0.001
    assert achieved_tasks(state(), state(buttons=pressed)) == [name]
    pressed[index] = layout.BUTTON_PRESS_DEPTH - 0.001
    assert achieved_tasks(state(), state(buttons=pressed)) == []


def test_grasp_family_needs_lift_and_hold():
    start = state()
    lifted_block = (0.35, 0.0, layout.BLOCK_FLAT_Z + tasks.LIFT_HEIGHT + 0.01)
    held = state(ee=lifted_block, fingers=(0.025, 0.025), block=lifted_block)
    assert "grasp_flat" in achieved_tasks(start, held)
    thrown = state(ee=(0.4, 0.2, 0.3), fingers=(0.025, 0.025), block=lifted_block)
    assert "grasp_flat" not in achieved_tasks(start, thrown)  # lifted but not held
    up_start = state(block=(0.35, 0.0, layout.BLOCK_UPRIGHT_Z), block_euler=UPRIGHT)
    up_block = (0.35, 0.0, layout.BLOCK_UPRIGHT_Z + tasks.LIFT_HEIGHT + 0.01)
    up_held = state(ee=up_block, fingers=(0.025, 0.025), block=up_block, block_euler=UPRIGHT)
    assert achieved_tasks(up_start, up_held) == ["grasp_upright"]


def test_drawer_region_tasks():
    in_drawer = (0.28, -0.43, layout.DRAWER_FLOOR_Z + layout.BLOCK_HALF_SIZE[2])
    start = state(block=in_drawer, drawer=0.14)
    out = state(block=(0.28, -0.3, layout.BLOCK_FLAT_Z), drawer=0.14)
    assert achieved_tasks(start, out) == ["grasp_lift"]
    edge = state(block=(0.28, -0.25, layout.BLOCK_FLAT_Z), drawer=0.14)
    swept = state(ee=(0.28, -0.3, 0.02), fingers=(0.0, 0.0), block=in_drawer, drawer=0.14)
    assert "sweep" in achieved_tasks(edge, swept)
    carried = state(ee=in_drawer, fingers=(0.025, 0.025), block=in_drawer, drawer=0.14)
    assert "sweep" not in achieved_tasks(edge, carried)


def test_shelf_tasks():
    shelf = (0.65, 0.15, layout.CABINET_TOP_Z + layout.BLOCK_HALF_SIZE[2])
    desk = state()
    assert achieved_tasks(desk, state(block=shelf)) == ["put_into_shelf"]
    assert "pull_out_of_shelf" in achieved_tasks(state(block=shelf), state(block=(0.5, 0.15, 0.3)))
    assert "pull_out_of_shelf" not in achieved_tasks(state(block=shelf), state(block=(0.55, 0.15, 0.175)))
    lifted_in_cubby = state(block=(0.65, 0.15, 0.26))  # straight up inside the cubby: not out
    assert "pull_out_of_shelf" not in achieved_tasks(state(block=shelf), lifted_in_cubby)
    assert "pull_out_of_shelf" not in achieved_tasks(state(block=shelf), state(block=(0.65, 0.15, 0.40)))


def test_rotate_knock_and_sweep_sideways():
    start = state(block_euler=(0.0, 0.0, 0.2))
    assert achieved_tasks(start, state(block_euler=(0.0, 0.0, 0.2 + math.radians(90)))) == ["rotate_left"]
    assert achieved_tasks(start, state(block_euler=(0.0, 0.0, 0.2 - math.radians(90)))) == ["rotate_right"]
    assert achieved_tasks(start, state(block_euler=(0.0, 0.0, 0.2 + math.radians(30)))) == []
    standing = state(block=(0.35, 0.0, layout.BLOCK_UPRIGHT_Z), block_euler=UPRIGHT)
    assert achieved_tasks(standing, state(block=(0.4, 0.0, layout.BLOCK_FLAT_Z))) == ["knock"]
    assert achieved_tasks(start, state(block=(0.36, 0.12, layout.BLOCK_FLAT_Z), block_euler=(0, 0, 0.2))) == [
        "sweep_left"
    ]
    assert achieved_tasks(
        start, state(block=(0.36, -0.12, layout.BLOCK_FLAT_Z), block_euler=(0, 0, 0.2))
    ) == ["sweep_right"]
    # a rolled block (90 deg about its long axis) is still flat and still counts as swept
    rolled = state(block=(0.36, 0.12, layout.BLOCK_FLAT_Z), block_euler=(math.pi / 2, 0, 0.2))
    assert "sweep_left" in achieved_tasks(start, rolled)


@pytest.fixture(scope="module")
def task_envs():
    return {t.name: PlayroomEnv(task=t.name) for t in TASKS}


@pytest.mark.parametrize("task", TASKS, ids=[t.name for t in TASKS])
def test_predicate_is_false_at_sampled_starts(task, task_envs):
    env = task_envs[task.name]
    for seed in START_SEEDS:
        env.reset(seed=seed)
        start = env.start_state
        assert not task.predicate(start, start), f"{task.name} true at the start (seed {seed})"
        # and it stays false while the arm holds still for a moment
        for _ in range(3):
            _, _, _, _, info = env.step(np.zeros(8, np.float32))
            assert not info["is_success"] and not info["physics_unstable"]
