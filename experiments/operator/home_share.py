"""How often scripted play is at the evaluation suite's start pose, and how often a task attempt starts there.

``python experiments/operator/home_share.py SEED MINUTES [--json=OUT]`` replays exactly what ``lerobot-play record --seed=SEED
--minutes=MINUTES`` records (``record_play`` with the default operator, 60 s episodes, no execution noise)
into a writer that keeps no frames, only the robot state, the operator's behaviour and its boundaries, and
prints:

- the share of frames whose end effector is within ``NEAR_M`` of ``layout.HOME_EE_POS`` (``near``), and of
  those also with both fingers at least ``OPEN_M`` open and the wrist level (|roll|, |pitch| below
  ``LEVEL_RAD``: ``at_home``, the neutral suite's start pose);
- the share of task attempts (a new behaviour that is one of the 18 tasks) whose first frame is ``near``
  / ``at_home``;
- the share of frames per behaviour group (task attempts, free play, rest, tidy_*).
"""

from __future__ import annotations

import json
import sys
from collections import Counter

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.datasets.human_play import record_play
from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.tasks import TASK_NAMES
from lerobot_play.operators.play_operator import PlayOperator

NEAR_M = 0.05
OPEN_M = 0.03
LEVEL_RAD = 0.1


class _Capture:
    camera_names: tuple[str, ...] = ()

    def __init__(self, ref):
        self.num_episodes, self._ref = 0, ref
        self.rows, self._pending = [], []

    def start_episode(self, seed, **_):
        self._pending = []

    def add_frame(self, state, environment_state, action, images=None, **_):
        op = self._ref[0]
        self._pending.append((np.array(state, dtype=np.float64), op.behaviour, bool(op.new_behaviour)))

    def save_episode(self):
        self.rows += self._pending
        self.num_episodes += 1
        return self.num_episodes

    def discard_episode(self):
        self._pending = []


def at_home(states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(near, at_home) masks of (N, 8) robot states."""
    near = np.linalg.norm(states[:, :3] - layout.HOME_EE_POS, axis=1) < NEAR_M
    open_ = (states[:, 6] >= OPEN_M) & (states[:, 7] >= OPEN_M)
    level = (np.abs(states[:, 3]) < LEVEL_RAD) & (np.abs(states[:, 4]) < LEVEL_RAD)
    return near, near & open_ & level


def group(name: str) -> str:
    if name in TASK_NAMES:
        return "task"
    if name == "rest" or name.startswith("tidy_"):
        return name if name == "rest" else "tidy"
    return "other"


def main(seed: int, minutes: float) -> dict:
    ref: list = [None]

    def factory(s):
        ref[0] = PlayOperator(seed=s)
        return ref[0]

    writer = _Capture(ref)
    stats = record_play(writer, int(round(minutes * 60 * F.FPS)), 60 * F.FPS, seed, operator_factory=factory)
    states = np.stack([r[0] for r in writer.rows])
    names = [r[1] for r in writer.rows]
    starts = np.array([r[2] and r[1] in TASK_NAMES for r in writer.rows])
    near, home = at_home(states)
    groups = Counter(group(n) for n in names)
    out = {
        "seed": seed,
        "minutes": minutes,
        "frames": len(states),
        "resets": stats.resets,
        "frames_near_home": round(float(near.mean()), 4),
        "frames_at_home": round(float(home.mean()), 4),
        "task_attempts": int(starts.sum()),
        "attempts_near_home": round(float(near[starts].mean()), 4),
        "attempts_at_home": round(float(home[starts].mean()), 4),
        "frame_share": {k: round(v / len(names), 4) for k, v in sorted(groups.items())},
        "behaviours_started": dict(sorted(stats.behaviours.items())),
    }
    return out


if __name__ == "__main__":
    result = main(int(sys.argv[1]), float(sys.argv[2]))
    text = json.dumps(result, indent=1)
    print(text)
    for arg in sys.argv[3:]:
        if arg.startswith("--json="):
            with open(arg.split("=", 1)[1], "w") as f:
                f.write(text + "\n")
