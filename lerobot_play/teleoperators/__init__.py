"""Teleoperators for ``lerobot-record``: the scripted play operator (``--teleop.type=play_operator``).

The keyboard / MuJoCo-viewer teleoperation of a person is ``lerobot-play record --operator=keyboard``
(:mod:`lerobot_play.teleoperators.viewer_teleop`), since it needs the viewer's window loop.
"""

from lerobot_play.teleoperators.config_play_operator import PlayOperatorTeleopConfig
from lerobot_play.teleoperators.play_operator_teleop import PlayOperatorTeleop

__all__ = ["PlayOperatorTeleop", "PlayOperatorTeleopConfig"]
