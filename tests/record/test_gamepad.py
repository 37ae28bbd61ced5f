"""The gamepad operator: stick and button mapping (headless), and the real pygame device path without a pad."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.teleoperators import gamepad_mapping as gm
from lerobot_play.teleoperators import keyboard_mapping as km
from lerobot_play.teleoperators.teleop_command import FINGER_OPEN, LINEAR_SPEED, YAW_SPEED
from lerobot_play.teleoperators.viewer_teleop import _step_command

OPEN = np.array([FINGER_OPEN, FINGER_OPEN])
NUM_AXES, NUM_BUTTONS = 6, 11  # an Xbox pad under SDL2: LX LY LT RX RY RT; A B X Y LB RB Back Start ...


def _reading(axes: dict[int, float] | None = None, pressed: tuple[int, ...] = ()):
    a = [0.0] * NUM_AXES
    for i, v in (axes or {}).items():
        a[i] = v
    return a, [i in pressed for i in range(NUM_BUTTONS)]


def test_sticks_move_the_right_axes_with_proportional_speed():
    lay = gm.GamepadLayout()
    cmd = gm.GamepadCommand()
    cmd.update(*_reading({lay.left_y: -1.0, lay.right_x: 1.0}))  # left stick fully up, right stick right
    a = cmd.action(0.0, OPEN)
    assert a[0] == pytest.approx(LINEAR_SPEED / F.FPS)  # +x
    assert a[5] == pytest.approx(-YAW_SPEED / F.FPS)  # yaw -
    assert a[1] == a[2] == 0 and not a[3:5].any() and not a[6:].any()
    cmd.update(*_reading({lay.left_x: -1.0, lay.right_y: 1.0}))  # left stick left, right stick down
    a = cmd.action(0.0, OPEN)
    assert a[1] == pytest.approx(LINEAR_SPEED / F.FPS) and a[2] == pytest.approx(-LINEAR_SPEED / F.FPS)
    assert a[0] == 0
    half = gm.DEADZONE + (1 - gm.DEADZONE) / 2  # half-way between the dead zone's edge and full deflection
    cmd.update(*_reading({lay.left_y: -half}))
    assert cmd.action(0.0, OPEN)[0] == pytest.approx(0.5 * LINEAR_SPEED / F.FPS)


def test_dead_zone_absorbs_stick_drift_and_is_continuous():
    cmd = gm.GamepadCommand()
    cmd.update(*_reading(dict.fromkeys(range(NUM_AXES), 0.9 * gm.DEADZONE)))
    assert not cmd.action(0.0, OPEN).any()
    assert gm.apply_deadzone(gm.DEADZONE + 1e-9) == pytest.approx(0.0, abs=1e-6)
    assert gm.apply_deadzone(-1.0) == -1.0 and gm.apply_deadzone(1.2) == 1.0
    with pytest.raises(ValueError, match="deadzone=1.0"):
        gm.GamepadCommand(deadzone=1.0)


def test_buttons_act_on_press_not_while_held():
    lay = gm.GamepadLayout()
    cmd = gm.GamepadCommand()
    for _ in range(5):  # A held for five steps: one toggle
        cmd.update(*_reading(pressed=(lay.gripper_button,)))
    assert not cmd.gripper_open
    a = cmd.action(0.0, OPEN)
    assert (a[6:8] < 0).all() and (a[6:8] >= F.ACTION_LOW[6:8]).all()  # closing, within the action box
    cmd.update(*_reading())
    cmd.update(*_reading(pressed=(lay.gripper_button,)))  # released and pressed again: open
    assert cmd.gripper_open
    cmd.update(*_reading(pressed=(lay.save_button,)))
    assert cmd.pop_episode_event() == "save" and cmd.pop_episode_event() is None
    cmd.update(*_reading(pressed=(lay.save_button,)))  # still held: no second request
    assert cmd.pop_episode_event() is None
    cmd.update(*_reading(pressed=(lay.discard_button,)))
    assert cmd.pop_episode_event() == "discard"


def test_a_reading_too_small_for_the_layout_names_the_counts():
    cmd = gm.GamepadCommand()
    with pytest.raises(ValueError, match="needs 5 axes and 8 buttons, got 2 axes and 8 buttons"):
        cmd.update([0.0, 0.0], [False] * 8)


def test_viewer_loop_takes_motion_from_the_pad_and_saves_from_either():
    keys, pad = km.KeyboardCommand(), gm.GamepadCommand()
    keys.on_key(km.KEY_UP, now=0.0)  # a key's motion is ignored while a pad drives
    pad.update(*_reading({gm.GamepadLayout().left_x: 1.0}))  # stick right: -y
    action, event = _step_command(keys, pad, 0.1, OPEN)
    assert action[0] == 0 and action[1] == pytest.approx(-LINEAR_SPEED / F.FPS) and event is None
    keys.on_key(km.KEY_ENTER, now=0.2)
    assert _step_command(keys, pad, 0.2, OPEN)[1] == "save"
    action, _ = _step_command(keys, None, 0.3, OPEN)  # no pad: the keys drive
    assert action[0] == pytest.approx(LINEAR_SPEED / F.FPS)


def test_gamepad_without_pygame_names_the_extra(monkeypatch):
    from lerobot_play.teleoperators.gamepad_device import INSTALL_HINT, PygameGamepad

    monkeypatch.setitem(sys.modules, "pygame", None)  # import pygame -> ImportError
    with pytest.raises(ImportError, match="lerobot_policy_play\\[gamepad\\]") as err:
        PygameGamepad()
    assert INSTALL_HINT in str(err.value)


def test_record_with_no_gamepad_connected_fails_before_writing(tmp_path):
    """Real pygame (SDL's offscreen video driver, no joystick): a clear error and no dataset directory."""
    root = tmp_path / "pad_play"
    env = dict(os.environ, SDL_VIDEODRIVER="offscreen", SDL_AUDIODRIVER="dummy")
    proc = subprocess.run(
        [sys.executable, "-m", "lerobot_play.cli", "record", f"--output_dir={root}", "--operator=gamepad"],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert proc.returncode != 0
    assert "operator=gamepad: no gamepad number 0 (pygame sees 0)" in proc.stderr
    assert not root.exists() and not any(tmp_path.iterdir())
