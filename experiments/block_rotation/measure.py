"""How continuous is ``observation.block_rotation`` in recorded play, next to the block's Euler angles?

Reads a play dataset (e.g. ``lerobot-play record --output_dir=DIR --minutes=10 --seed=3``) and prints, per
dim, the largest frame-to-frame step within an episode of the block's Euler angles
(``observation.environment_state`` dims 3-5) and of the block rotation, and how many steps exceed 1 (rad
for the angles; the rotation's entries lie in [-1, 1]).

``lelint`` reads only ``observation.state`` (as joint angles), so it never sees either signal in a play
dataset. The script therefore also writes a view of the data, ``VIEW`` (default ``DIR.lint_view``), a
LeRobotDataset with the same episodes, fps and actions whose ``observation.state`` is the 9 dims
``block_roll, block_pitch, block_yaw, block_r00 ... block_r21``, runs ``lelint check VIEW --json`` on it and
counts its DISCONTINUITY and JITTER errors on the Euler dims (0-2) and on the rotation dims (3-8).

Usage: ``PYTHONPATH=. .venv/bin/python experiments/block_rotation/measure.py DIR [VIEW]``
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from collections import Counter
from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.rollout.columns import read_columns

EULER = ("block_roll", "block_pitch", "block_yaw")


def steps(values: np.ndarray, episodes: np.ndarray) -> np.ndarray:
    """|frame-to-frame step| of each column, within episodes only."""
    same = episodes[1:] == episodes[:-1]
    return np.abs(np.diff(values, axis=0))[same]


def write_view(root: Path, view: Path, euler: np.ndarray, rotation: np.ndarray, cols: dict) -> None:
    from lerobot.datasets import LeRobotDataset

    shutil.rmtree(view, ignore_errors=True)
    names = list(EULER + F.BLOCK_ROTATION_NAMES)
    features = {
        F.OBS_STATE: {"dtype": "float32", "shape": (len(names),), "names": names},
        F.ACTION: {"dtype": "float32", "shape": (F.ACTION_DIM,), "names": list(F.ACTION_NAMES)},
    }
    ds = LeRobotDataset.create("local/lint_view", F.FPS, features, root=view, use_videos=False)
    state = np.concatenate([euler, rotation], axis=1).astype(np.float32)
    episodes = cols["episode_index"]
    for episode in np.unique(episodes):
        for i in np.flatnonzero(episodes == episode):
            ds.add_frame({F.OBS_STATE: state[i], F.ACTION: cols[F.ACTION][i], "task": "play"})
        ds.save_episode()
    ds.finalize()


def main() -> None:
    root = Path(sys.argv[1])
    view = Path(sys.argv[2]) if len(sys.argv) > 2 else root.with_name(root.name + ".lint_view")
    cols = read_columns(root, (F.OBS_ENV_STATE, F.OBS_BLOCK_ROTATION, F.ACTION, "episode_index"))
    euler = cols[F.OBS_ENV_STATE][:, 3:6]
    rotation = cols[F.OBS_BLOCK_ROTATION]
    episodes = cols["episode_index"]
    print(f"{root}: {len(episodes)} frames, {len(np.unique(episodes))} episodes")
    for label, names, values in (("euler", EULER, euler), ("rotation", F.BLOCK_ROTATION_NAMES, rotation)):
        step = steps(values, episodes)
        for name, column in zip(names, step.T, strict=True):
            print(f"  {label:8s} {name:12s} largest step {column.max():.3f}, steps > 1: {(column > 1).sum()}")
        print(f"  {label:8s} largest step of any dim {step.max():.3f}")

    write_view(root, view, euler, rotation, cols)
    report = view.with_name(view.name + ".json")
    lelint = Path(sys.executable).with_name("lelint")
    subprocess.run([str(lelint), "check", str(view), f"--json={report}", "--fail-on=info"], check=False)
    findings = json.loads(report.read_text())["findings"]
    counts: Counter = Counter()
    for f in findings:
        if f["severity"] == "error" and f["check"] in ("DISCONTINUITY", "JITTER"):
            group = "euler (dims 0-2)" if int(f["joint"]) < 3 else "rotation (dims 3-8)"
            counts[(f["check"], group)] += 1
    for check in ("DISCONTINUITY", "JITTER"):
        for group in ("euler (dims 0-2)", "rotation (dims 3-8)"):
            print(f"  lelint {check} errors on {group}: {counts[(check, group)]}")


if __name__ == "__main__":
    main()
