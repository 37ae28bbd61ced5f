"""A tiny waypoint driver for the arm (a uniquely named module: importable from any test dir)."""

from __future__ import annotations

import numpy as np

from lerobot_play.envs.playroom.env import PlayroomEnv

POS_STEP_LIMIT = 0.02  # m per control step, the action bound
FINGER_STEP_LIMIT = 0.005  # m per control step, the action bound


def drive_to(env: PlayroomEnv, pos, fingers=None, steps: int = 40) -> list[dict]:
    """Move the end-effector target towards ``pos`` (and fingers to ``fingers``); return the infos."""
    infos = []
    target = np.asarray(pos, dtype=np.float64)
    for _ in range(steps):
        action = np.zeros(8)
        action[:3] = np.clip(target - env.controller.target_pos, -POS_STEP_LIMIT, POS_STEP_LIMIT)
        if fingers is not None:
            delta = np.asarray(fingers) - env.controller.finger_target
            action[6:] = np.clip(delta, -FINGER_STEP_LIMIT, FINGER_STEP_LIMIT)
        *_, info = env.step(action)
        infos.append(info)
    return infos
