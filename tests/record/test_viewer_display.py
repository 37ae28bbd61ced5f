"""A person at the keyboard, for real: ``lerobot-play record --operator=keyboard`` opens the MuJoCo viewer on a
virtual X display (Xvfb, Mesa's software OpenGL), gets X key events through the window, and records them.

The key-to-action mapping itself is tested without a display in ``test_record_paths.py``; here the whole
path runs: X server -> GLFW -> the viewer's key callback -> the mapping -> the env -> the crash-safe writer,
and the episode controls (save, discard, closing the window, Ctrl-C).
"""

from __future__ import annotations

import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import xdisplay

from lerobot_play.datasets import features as F
from lerobot_play.teleoperators.keyboard_mapping import HOLD_S

pytestmark = [pytest.mark.skipif(bool(xdisplay.MISSING), reason=xdisplay.SKIP_REASON), pytest.mark.slow]

WINDOW = "MuJoCo"
LET_GO_S = HOLD_S + 0.6
"""Wait after the last press of a key until its motion has stopped (with room for a slow software renderer)."""


@pytest.fixture(scope="module")
def display():
    with xdisplay.virtual_display() as name:
        yield name


class _Recording:
    """``lerobot-play record --operator=keyboard`` on ``display``, its output read line by line."""

    def __init__(self, root: Path, display: str) -> None:
        exe = Path(sys.executable).with_name("lerobot-play")
        env = {**os.environ, "DISPLAY": display, "MUJOCO_GL": "glfw"}
        env.pop("PYTHONUNBUFFERED", None)  # the command itself must flush what a person waits for
        self.proc = subprocess.Popen(
            [str(exe), "record", "--operator=keyboard", f"--output_dir={root}", "--seed=0"],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        self.lines: queue.Queue[str] = queue.Queue()
        self.output: list[str] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self.display = display
        try:
            self.window = xdisplay.wait_for_window(display, WINDOW)
        except BaseException:
            self.kill()
            raise

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.output.append(line)
            self.lines.put(line)

    def press(self, key: str, times: int = 1) -> None:
        xdisplay.press(self.display, self.window, key, times)

    def hold(self, key: str, seconds: float) -> None:
        """Hold ``key`` for about ``seconds`` (presses at the auto-repeat rate), then let go."""
        self.press(key, max(1, round(seconds / 0.05)))
        time.sleep(LET_GO_S)

    def expect(self, text: str, timeout_s: float = 60.0) -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            try:
                if text in self.lines.get(timeout=0.5):
                    return
            except queue.Empty:
                if self.proc.poll() is not None:
                    break
        raise AssertionError(f"no line with {text!r}; output so far:\n{''.join(self.output)}")

    def finish(self, timeout_s: float = 60.0) -> str:
        self.proc.wait(timeout_s)
        self._reader.join(timeout_s)  # it ends at the pipe's end of file
        return "".join(self.output)

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(10)


def _episodes(root: Path, producer: str = "keyboard_teleop/v1") -> list[dict[str, np.ndarray]]:
    from lerobot.datasets import LeRobotDataset

    ds = LeRobotDataset("local/kb", root=root, video_backend="pyav")  # the stock loader
    table = ds.hf_dataset.data.table
    index = np.asarray(table.column("episode_index").to_pylist())
    assert set(table.column(F.PRODUCER_KEY).to_pylist()) == {producer}
    assert set(table.column(F.SOURCE_KEY).to_pylist()) == {"human"}
    columns = {key: np.asarray(table.column(key).to_pylist()) for key in (F.ACTION, F.OBS_STATE)}
    return [{key: value[index == e] for key, value in columns.items()} for e in range(ds.num_episodes)]


def _moving(actions: np.ndarray, axis: int) -> int:
    return int((actions[:, axis] != 0).sum())


def test_keys_in_the_viewer_window_drive_the_arm_and_the_episodes(tmp_path, display):
    root = tmp_path / "kb"
    rec = _Recording(root, display)
    try:
        rec.hold("Up", 0.75)  # +x
        rec.press("Return")
        rec.expect("saved episode 0")
        rec.hold("Prior", 0.5)  # +z (PgUp), then discarded
        rec.press("Delete")
        rec.expect("discarded the episode in progress")
        rec.hold("Left", 0.75)  # +y
        rec.press("KP_Enter")
        rec.expect("saved episode 1")
        rec.hold("Down", 1.5)  # -x, then the window's close button: kept (longer than MIN_EPISODE_S)
        xdisplay.request_close(display, rec.window)
        out = rec.finish()
    finally:
        rec.kill()
    assert rec.proc.returncode == 0, out
    assert "3 episodes (3 new)" in out, out
    first, second, third = _episodes(root)
    # each episode moved along its own key's axis only, in the key's direction
    assert _moving(first[F.ACTION], 0) >= 10 and (first[F.ACTION][:, 0] >= 0).all()
    assert _moving(first[F.ACTION], 1) == _moving(first[F.ACTION], 2) == 0
    assert first[F.OBS_STATE][-1, 0] - first[F.OBS_STATE][0, 0] > 0.03  # the hand went +x
    assert _moving(second[F.ACTION], 1) >= 10 and (second[F.ACTION][:, 1] >= 0).all()
    assert _moving(second[F.ACTION], 0) == _moving(second[F.ACTION], 2) == 0  # the +z frames were dropped
    assert second[F.OBS_STATE][0, 2] - first[F.OBS_STATE][-1, 2] > 0.02  # ...but the hand did rise
    assert _moving(third[F.ACTION], 0) >= 10 and (third[F.ACTION][:, 0] <= 0).all()


def test_ctrl_c_in_the_viewer_keeps_the_saved_episodes_and_drops_the_one_in_progress(tmp_path, display):
    root = tmp_path / "kb"
    rec = _Recording(root, display)
    try:
        rec.hold("Up", 0.5)
        rec.press("Return")
        rec.expect("saved episode 0")
        rec.hold("Left", 1.5)
        rec.proc.send_signal(signal.SIGINT)
        out = rec.finish()
    finally:
        rec.kill()
    assert "interrupted: the episode in progress was dropped; 1 episodes kept" in out, out
    (only,) = _episodes(root)
    assert _moving(only[F.ACTION], 0) >= 5 and _moving(only[F.ACTION], 1) == 0


def test_a_virtual_gamepad_drives_the_arm_and_the_episodes(tmp_path, display):
    pytest.importorskip("pygame", reason="the gamepad extra (pygame) is not installed")
    root = tmp_path / "pad"
    child = Path(__file__).with_name("gamepad_child.py")
    out = subprocess.run(
        [sys.executable, str(child), str(root)],
        env={**os.environ, "DISPLAY": display, "MUJOCO_GL": "glfw", "SDL_AUDIODRIVER": "dummy"},
        capture_output=True,
        text=True,
        timeout=180,
    )
    log = out.stdout + out.stderr[-3000:]
    assert out.returncode == 0, log
    assert "gamepad: " in out.stdout and "saved episode 0" in out.stdout, log
    assert "discarded the episode in progress" in out.stdout, log
    assert "2 episodes (2 new)" in out.stdout, log
    first, second = _episodes(root, producer="gamepad_teleop/v1")
    # left stick up: +x only, then A closed the gripper (negative finger deltas)
    assert _moving(first[F.ACTION], 0) >= 10 and (first[F.ACTION][:, 0] >= 0).all()
    assert _moving(first[F.ACTION], 1) == _moving(first[F.ACTION], 2) == 0
    assert (first[F.ACTION][:, 6:8] < 0).any() and first[F.OBS_STATE][-1, 6] < first[F.OBS_STATE][0, 6]
    assert first[F.OBS_STATE][-1, 0] - first[F.OBS_STATE][0, 0] > 0.03
    # right stick up (+z) was discarded with Back; the left stick's +y was kept when the window closed
    assert _moving(second[F.ACTION], 1) >= 10 and (second[F.ACTION][:, 1] >= 0).all()
    assert _moving(second[F.ACTION], 0) == _moving(second[F.ACTION], 2) == 0
    assert second[F.OBS_STATE][0, 2] - first[F.OBS_STATE][-1, 2] > 0.02
