"""Policies registered with LeRobot (configs only are imported here; modeling modules load lazily)."""

from lerobot_play.policies.gcbc import GCBCConfig
from lerobot_play.policies.lmp import LMPConfig
from lerobot_play.policies.play_bc import PlayBCConfig

__all__ = ["GCBCConfig", "LMPConfig", "PlayBCConfig"]
