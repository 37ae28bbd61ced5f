"""When a play scene is stuck and a person would tidy up: the block unreachable or left in the drawer.

Continuous play (no resets between episodes) can strand the block where the operator gets nothing more
out of it. Two rules, shared by the fast recorder (:func:`lerobot_play.datasets.human_play.record_play`,
checked at the end of each episode) and the ``playroom_sim`` robot of stock ``lerobot-record`` (checked
after every action: the Robot API has no episode boundary):

- the block has not moved by ``STUCK_DIST`` for ``STUCK_S`` (the operator cannot reach it);
- the block has lain in the drawer for ``DRAWER_STUCK_S``. It moves with the drawer, so it is never
  still there, and grasp_lift out of the drawer often fails: seed 0 left it there for 25 of 32 minutes
  under MuJoCo 4.1.0 (docs/play_data.md).
"""

from __future__ import annotations

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom.tasks import block_in_drawer

STUCK_S = 45.0
"""Reset the scene when the block has not moved for this long (s)."""
STUCK_DIST = 0.01
"""Block displacement that counts as moving (m)."""
DRAWER_STUCK_S = 60.0
"""Reset the scene when the block has lain in the drawer this long (s): time for several attempts to lift it
out (each ends within ``play_operator.MAX_BEHAVIOUR_S``) between other play."""
_DRAWER = F.ENV_NAMES.index("drawer")


class StuckWatch:
    """Counts, frame by frame, how long the block has lain still and how long it has lain in the drawer.

    Args:
        environment_state: the (11,) environment state the counts start from (after a scene reset).
    """

    def __init__(self, environment_state: np.ndarray) -> None:
        self.restart(environment_state)

    def restart(self, environment_state: np.ndarray) -> None:
        """Start counting afresh from ``environment_state`` (call after every scene reset)."""
        self.still_frames = 0
        self.drawer_frames = 0
        self._anchor = environment_state[:3].copy()

    def update(self, environment_state: np.ndarray) -> None:
        """Count one more frame, ``environment_state`` being the state after it."""
        moved = environment_state[:3] - self._anchor
        if np.sqrt(moved.dot(moved)) > STUCK_DIST:  # np.linalg.norm's own arithmetic, in the state's dtype
            self.still_frames, self._anchor = 0, environment_state[:3].copy()
        else:
            self.still_frames += 1
        x, y, z = environment_state[:3].tolist()
        if block_in_drawer(x, y, z, float(environment_state[_DRAWER])):
            self.drawer_frames += 1
        else:
            self.drawer_frames = 0

    def stuck(self) -> str:
        """Why the scene should be reset now ('' while it should not)."""
        if self.still_frames > STUCK_S * F.FPS:
            return f"the block has not moved for {self.still_frames / F.FPS:.0f} s (STUCK_S={STUCK_S:g})"
        if self.drawer_frames > DRAWER_STUCK_S * F.FPS:
            return (
                f"the block has lain in the drawer for {self.drawer_frames / F.FPS:.0f} s "
                f"(DRAWER_STUCK_S={DRAWER_STUCK_S:g})"
            )
        return ""
