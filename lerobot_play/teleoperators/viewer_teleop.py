"""A person plays in a MuJoCo viewer window with the keyboard or a gamepad; frames go to the crash-safe writer.

``lerobot-play record --operator=keyboard|gamepad --output_dir=DIR`` opens ``mujoco.viewer.launch_passive``
on the Playroom and runs the scene in real time (30 Hz). Keyboard (see
:mod:`lerobot_play.teleoperators.keyboard_mapping`): numpad or arrows/PgUp/PgDn/Home/End move the end
effector, 5/Insert toggles the gripper, Enter saves the episode, ./Delete discards it. Gamepad (see
:mod:`lerobot_play.teleoperators.gamepad_mapping`): sticks move, A toggles the gripper, Start saves, Back
discards (the keyboard's Enter and Delete work too). Closing the window saves the episode in progress if it is at
least :data:`MIN_EPISODE_S` long; Ctrl-C drops it. Needs a display (X11/Wayland with GLFW); the key and
stick mappings are tested headless, and whole recordings on a virtual X display (Xvfb) with X key events and
a virtual SDL joystick (``tests/record/test_viewer_display.py``).
"""

from __future__ import annotations

import contextlib
import signal
import threading
import time
from collections.abc import Iterator
from typing import TYPE_CHECKING

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.datasets.writer import PlayDatasetWriter
from lerobot_play.teleoperators.keyboard_mapping import KeyboardCommand

if TYPE_CHECKING:
    from lerobot_play.teleoperators.gamepad_mapping import GamepadCommand

MIN_EPISODE_S = 1.0
"""Shortest episode kept when the window is closed (s)."""


@contextlib.contextmanager
def _ctrl_c_as_flag() -> Iterator[threading.Event]:
    """Ctrl-C (SIGINT) sets the yielded event instead of raising inside the viewer loop.

    A ``KeyboardInterrupt`` raised in the middle of ``viewer.sync()`` or a physics step can leave the
    viewer's render thread waiting on the loop forever, so the loop polls the event and stops cleanly.
    Outside the main thread (where no handler can be installed) Ctrl-C raises as usual.
    """
    stop = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return
    previous = signal.signal(signal.SIGINT, lambda signum, frame: stop.set())
    try:
        yield stop
    finally:
        signal.signal(signal.SIGINT, previous)


def record_viewer_play(
    writer: PlayDatasetWriter,
    seed: int = 0,
    image_size: tuple[int, int] = (128, 128),
    gamepad=None,
) -> None:
    """Run the viewer loop until the window is closed, committing episodes on Enter (or Start).

    Args:
        writer: where the episodes go.
        seed: scene seed of the first reset; each reset after an instability uses the next integer.
        image_size: camera image size, when the writer records cameras.
        gamepad: an opened :class:`~lerobot_play.teleoperators.gamepad_device.PygameGamepad` to play with
            (polled every step; its sticks and buttons drive the arm); None: the keyboard.
    """
    import mujoco.viewer

    from lerobot_play.datasets.human_play import make_play_env
    from lerobot_play.teleoperators.gamepad_mapping import GamepadCommand

    env = make_play_env(writer.camera_names, image_size)
    obs, _ = env.reset(seed=seed)
    keys = KeyboardCommand()
    pad = GamepadCommand(layout=gamepad.layout) if gamepad is not None else None
    lock = threading.Lock()

    def on_key(keycode: int) -> None:
        with lock:
            keys.on_key(keycode, time.monotonic())

    period = 1.0 / F.FPS
    reset_seed = seed  # the seed of the scene reset the current episode started from (``episode_seed``)
    writer.start_episode(seed=reset_seed)
    with (
        _ctrl_c_as_flag() as interrupted,
        mujoco.viewer.launch_passive(env.physics.model, env.physics.data, key_callback=on_key) as viewer,
    ):
        next_tick = time.monotonic()
        while viewer.is_running() and not interrupted.is_set():
            now = time.monotonic()
            fingers = obs[F.ENV_KEY_STATE][6:8]
            with lock:
                if pad is not None:
                    pad.update(*gamepad.read())
                action, event = _step_command(keys, pad, now, fingers)
            if event == "save" and writer.pending_frames:
                writer.save_episode()
                # flushed, here and below: a person (or a pipe) waits on these lines
                print(f"saved episode {writer.num_episodes - 1}", flush=True)
                writer.start_episode(seed=reset_seed)
            elif event == "discard":
                writer.discard_episode()
                print("discarded the episode in progress", flush=True)
                writer.start_episode(seed=reset_seed)
            writer.add_frame(
                obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE], action, obs.get(F.ENV_KEY_PIXELS)
            )
            with viewer.lock():
                obs, _, terminated, _, info = env.step(action)
            viewer.sync()
            if terminated:
                print(
                    f"physics unstable ({info['unstable_reason']}): episode discarded, scene reset",
                    flush=True,
                )
                writer.discard_episode()
                reset_seed += 1
                obs, _ = env.reset(seed=reset_seed)
                writer.start_episode(seed=reset_seed)
            next_tick += period
            time.sleep(max(0.0, next_tick - time.monotonic()))
    if interrupted.is_set():  # Ctrl-C: the caller drops the episode in progress
        env.close()
        raise KeyboardInterrupt
    if writer.pending_frames >= MIN_EPISODE_S * F.FPS:
        writer.save_episode()
    env.close()


def _step_command(
    keys: KeyboardCommand, pad: GamepadCommand | None, now: float, fingers
) -> tuple[np.ndarray, str | None]:
    """This step's action and episode event: the pad drives the arm when there is one, else the keys.

    With a gamepad the keyboard's save and discard keys still work (its motion keys do not).
    """
    if pad is None:
        return keys.action(now, fingers), keys.pop_episode_event()
    return pad.action(now, fingers), pad.pop_episode_event() or keys.pop_episode_event()
