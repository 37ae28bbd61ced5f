"""The three ways to record: `lerobot-play record`, stock `lerobot-record`, and the keyboard mapping."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.datasets.labeling import load_play_arrays
from lerobot_play.envs.playroom.state import block_rotation_feature
from lerobot_play.operators.play_operator import PRODUCER
from lerobot_play.scripts import record
from lerobot_play.teleoperators import keyboard_mapping as km


def _load(root: Path):
    from lerobot.datasets import LeRobotDataset

    return LeRobotDataset("local/human_play", root=root, video_backend="pyav")


def test_lerobot_play_record_writes_resumes_and_refuses(tmp_path, capsys):
    root = tmp_path / "play"
    args = [f"--output_dir={root}", "--minutes=0.3", "--episode_seconds=2", "--seed=3"]
    record.main(args)
    ds = _load(root)
    assert ds.num_episodes >= 2 and len(ds) >= 180  # 6 s of play in >= 2 s episodes
    lengths = np.diff(
        np.r_[
            0,
            np.flatnonzero(np.diff(load_play_arrays(root, "local/human_play")["episode_index"])) + 1,
            len(ds),
        ]
    )
    assert (lengths >= 60).all() and (lengths <= 60 + 15 * F.FPS).all()  # cut at a boundary after 2 s
    item = ds[0]
    assert item[F.SOURCE_KEY] == "human" and item["producer"] == PRODUCER
    assert set(ds.features) >= {F.OBS_STATE, F.OBS_ENV_STATE, F.ACTION, F.SOURCE_KEY}
    actions = load_play_arrays(root, "local/human_play")["actions"]
    assert (actions >= F.ACTION_LOW - 1e-6).all() and (actions <= F.ACTION_HIGH + 1e-6).all()
    with pytest.raises(SystemExit, match="resume"):
        record.main(args)
    before = ds.num_episodes
    record.main([*args[:-1], "--seed=3", "--resume=true", "--minutes=0.03"])
    assert _load(root).num_episodes > before
    assert "episodes" in capsys.readouterr().out


def test_execution_noise_records_the_operators_actions_and_is_seeded(tmp_path):
    args = ["--minutes=0.1", "--episode_seconds=2", "--seed=3"]
    for name, extra in (
        ("clean", []),
        ("noisy", ["--execution_noise=0.004"]),
        ("again", ["--execution_noise=0.004"]),
    ):
        record.main([f"--output_dir={tmp_path / name}", *args, *extra])
    clean, noisy, again = (
        load_play_arrays(tmp_path / n, "local/human_play") for n in ("clean", "noisy", "again")
    )
    assert _load(tmp_path / "noisy")[0]["producer"] == f"{PRODUCER}+execution_noise=0.004"
    np.testing.assert_array_equal(noisy["states"], again["states"])  # the noise is seeded
    np.testing.assert_array_equal(noisy["states"][0], clean["states"][0])
    n = min(len(noisy["states"]), len(clean["states"]))
    assert (
        np.abs(noisy["states"][60:n, :3] - clean["states"][60:n, :3]).max() > 1e-3
    )  # the arm moved differently
    # the stored actions are the operator's smooth ones, not the executed i.i.d. noisy ones (~4.5 mm jerk)
    jerk = np.abs(np.diff(noisy["actions"][:, :3], axis=0)).mean()
    assert jerk < 0.5 * 0.004


def test_record_config_rejects_bad_flags():
    with pytest.raises(SystemExit, match="minutes=-1"):
        record.main(["--output_dir=x", "--minutes=-1"])
    with pytest.raises(SystemExit, match="cameras: 'nope'"):
        record.main(["--output_dir=x", "--cameras=[nope]"])
    with pytest.raises(SystemExit, match="operator='vr'"):
        record.main(["--output_dir=x", "--operator=vr"])
    with pytest.raises(SystemExit, match="execution_noise=-0.1"):
        record.main(["--output_dir=x", "--execution_noise=-0.1"])
    with pytest.raises(SystemExit, match="only the scripted operator"):
        record.main(["--output_dir=x", "--operator=keyboard", "--execution_noise=0.004"])


def test_stock_lerobot_record_with_sim_robot_and_play_operator(tmp_path):
    root = tmp_path / "rec"
    exe = Path(sys.executable).with_name("lerobot-record")
    cmd = [
        str(exe), "--robot.type=playroom_sim", "--robot.seed=1", "--teleop.type=play_operator",
        "--dataset.repo_id=local/rec", f"--dataset.root={root}", "--dataset.single_task=play",
        "--dataset.fps=30", "--dataset.episode_time_s=2", "--dataset.reset_time_s=0", "--dataset.num_episodes=1",
        "--dataset.push_to_hub=false", "--dataset.video=false", "--display_data=false", "--play_sounds=false",
    ]  # fmt: skip
    out = subprocess.run(
        cmd, capture_output=True, text=True, timeout=180, env={**os.environ, "HF_HUB_OFFLINE": "1"}
    )
    assert out.returncode == 0, out.stderr[-3000:]
    from lerobot.datasets import LeRobotDataset

    ds = LeRobotDataset("local/rec", root=root, video_backend="pyav")
    assert ds.num_episodes == 1 and len(ds) >= 20  # real time: ~60 frames, fewer on a loaded machine
    names = ds.features[F.OBS_STATE]["names"]  # 19 scalars (robot 8 + env 11), then the block rotation's 6
    assert names == list(F.FULL_STATE_NAMES + F.BLOCK_ROTATION_NAMES)
    states = np.asarray(ds.hf_dataset.data.table.column(F.OBS_STATE).to_pylist(), dtype=np.float32)
    rotations = np.stack([block_rotation_feature(s[F.STATE_DIM : F.FULL_STATE_DIM]) for s in states])
    np.testing.assert_array_equal(states[:, F.FULL_STATE_DIM :], rotations)  # as the play writer writes it
    assert ds.features[F.ACTION]["names"] == list(F.ACTION_NAMES)
    actions = ds.hf_dataset.data.table.column(F.ACTION).to_pylist()
    assert np.abs(np.asarray(actions)).sum() > 0  # the operator moved the arm


def test_keyboard_keys_move_the_right_axis_and_expire():
    cmd = km.KeyboardCommand()
    fingers = np.array([km.FINGER_OPEN, km.FINGER_OPEN])
    assert not cmd.action(0.0, fingers).any()
    cmd.on_key(km.KEY_UP, now=0.0)  # +x
    cmd.on_key(km.KEY_PAGE_DOWN, now=0.0)  # -z
    a = cmd.action(0.1, fingers)
    assert a[0] == pytest.approx(km.LINEAR_SPEED / F.FPS) and a[2] == pytest.approx(-km.LINEAR_SPEED / F.FPS)
    assert a[1] == 0 and not a[3:].any()
    assert not cmd.action(0.1 + km.HOLD_S, fingers)[:3].any()  # released: motion stops within HOLD_S
    cmd.on_key(km.KEY_HOME, now=1.0)  # yaw +
    assert cmd.action(1.0, fingers)[5] > 0


def test_keyboard_gripper_toggle_and_episode_events():
    cmd = km.KeyboardCommand()
    cmd.on_key(km.KEY_INSERT, now=0.0)  # close
    a = cmd.action(0.0, np.array([0.04, 0.04]))
    assert (a[6:8] < 0).all() and (a[6:8] >= F.ACTION_LOW[6:8]).all()
    cmd.on_key(km.KEY_ENTER, now=0.0)
    assert cmd.pop_episode_event() == "save" and cmd.pop_episode_event() is None
    cmd.on_key(km.KEY_DELETE, now=0.0)
    assert cmd.pop_episode_event() == "discard"
    cmd.on_key(ord("W"), now=0.0)  # letters belong to the viewer: ignored
    assert not cmd.action(0.0, np.array([0.0, 0.0]))[:6].any()


def test_record_with_a_camera_writes_decodable_video(tmp_path):
    root = tmp_path / "cam"
    record.main(
        [
            f"--output_dir={root}",
            "--minutes=0.03",
            "--episode_seconds=1",
            "--cameras=[side]",
            "--image_size=64",
        ]
    )
    ds = _load(root)
    key = F.OBS_IMAGES_PREFIX + "side"
    assert key in ds.meta.video_keys
    frame = ds[len(ds) // 2][key]
    assert tuple(frame.shape) == (3, 64, 64) and float(frame.std()) > 0.01  # a real rendered image


def test_ctrl_c_keeps_every_completed_episode(tmp_path):
    import signal
    import time

    root = tmp_path / "play"
    cmd = [
        sys.executable,
        "-m",
        "lerobot_play.cli",
        "record",
        f"--output_dir={root}",
        "--minutes=30",
        "--episode_seconds=1",
    ]
    # A command started in the background by a non-interactive shell (`cmd &`, as CI runners may) inherits
    # SIGINT ignored, and then Python installs no KeyboardInterrupt handler: give the child the default.
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 120
    while not (root / "meta" / "info.json").exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    try:
        out, _ = proc.communicate(timeout=180)  # ~1-2 s normally
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGINT)  # a second Ctrl-C, then give up with what it printed
        try:
            out, _ = proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
        raise AssertionError(f"record did not exit within 180 s of Ctrl-C; its output:\n{out}") from None
    assert proc.returncode == 0 and "interrupted" in out, out
    kept = int(out.split("dropped; ")[1].split()[0])
    assert kept >= 1 and _load(root).num_episodes == kept  # what it reports is exactly what is on disk
    assert sorted(p.name for p in tmp_path.iterdir()) == ["play"]  # no live/next left over, the lock deleted
