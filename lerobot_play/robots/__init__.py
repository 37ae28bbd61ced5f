"""Simulated robots for ``lerobot-record`` (``--robot.type=playroom_sim``)."""

from lerobot_play.robots.config_playroom_sim import PlayroomSimConfig
from lerobot_play.robots.playroom_sim import PlayroomSim

__all__ = ["PlayroomSim", "PlayroomSimConfig"]
