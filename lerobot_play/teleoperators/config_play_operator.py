"""Config of the scripted play operator as a LeRobot teleoperator (``--teleop.type=play_operator``)."""

from __future__ import annotations

from dataclasses import dataclass

from lerobot.teleoperators.config import TeleoperatorConfig


@TeleoperatorConfig.register_subclass("play_operator")
@dataclass(kw_only=True)
class PlayOperatorTeleopConfig(TeleoperatorConfig):
    """The stochastic play operator driving a ``playroom_sim`` robot from stock ``lerobot-record``.

    Args:
        seed: operator seed (behaviour choices, parameters, tremor).
        sim_id: ``sim_id`` of the ``playroom_sim`` robot whose scene the operator watches.
    """

    seed: int = 0
    sim_id: str = "default"
