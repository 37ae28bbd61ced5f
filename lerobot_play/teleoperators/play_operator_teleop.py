"""The scripted play operator as a LeRobot ``Teleoperator`` (``--teleop.type=play_operator``).

The Teleoperator API hands ``get_action()`` no observation, so the operator reads the scene from the
connected ``playroom_sim`` robot with the same ``sim_id`` (:func:`lerobot_play.robots.playroom_sim.live_sim`)
and re-syncs whenever that robot resets its scene.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from lerobot.teleoperators.teleoperator import Teleoperator

from lerobot_play.datasets import features as F
from lerobot_play.teleoperators.config_play_operator import PlayOperatorTeleopConfig

if TYPE_CHECKING:
    from lerobot_play.operators.play_operator import PlayOperator


class PlayOperatorTeleop(Teleoperator):
    """Scripted stochastic play; ``get_action()`` keys equal the ``playroom_sim`` action features."""

    config_class = PlayOperatorTeleopConfig
    name = "play_operator"

    def __init__(self, config: PlayOperatorTeleopConfig):
        super().__init__(config)
        self.config = config
        self._operator: PlayOperator | None = None
        self._seen_reset = -1

    @property
    def action_features(self) -> dict[str, type]:
        return dict.fromkeys(F.ACTION_NAMES, float)

    @property
    def feedback_features(self) -> dict[str, type]:
        return {}

    @property
    def is_connected(self) -> bool:
        return self._operator is not None

    @property
    def is_calibrated(self) -> bool:
        return True

    def connect(self, calibrate: bool = True) -> None:
        from lerobot_play.operators.play_operator import PlayOperator

        self._operator = PlayOperator(seed=self.config.seed)
        self._seen_reset = -1

    def calibrate(self) -> None:
        """Nothing to calibrate."""

    def configure(self) -> None:
        """Nothing to configure."""

    def get_action(self) -> dict[str, Any]:
        from lerobot_play.robots.playroom_sim import live_sim

        if self._operator is None:
            raise RuntimeError(f"{self} is not connected; call connect() first")
        sim = live_sim(self.config.sim_id)
        agent_pos, env_state = sim.state
        if sim.reset_count != self._seen_reset:
            self._operator.reset(agent_pos, env_state)
            self._seen_reset = sim.reset_count
        action = self._operator.act(agent_pos, env_state)
        return dict(zip(F.ACTION_NAMES, action.tolist(), strict=True))

    def send_feedback(self, feedback: dict[str, Any]) -> None:
        """No feedback channel."""

    def disconnect(self) -> None:
        self._operator = None
