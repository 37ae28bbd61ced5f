"""Policies registered with LeRobot (configs only are imported here; modeling modules load lazily)."""

from lerobot_play.policies.play_bc import PlayBCConfig

__all__ = ["PlayBCConfig"]
