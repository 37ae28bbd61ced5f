"""Configuration of GCBC (goal-conditioned behaviour cloning), LMP's baseline: LMP's decoder without z.

Registered with LeRobot as policy type ``gcbc`` (``lerobot-train --policy.type=gcbc``). It has no fields
of its own: everything (goal, decoder, windows, acting, optimizer) is shared with LMP and documented on
:class:`~lerobot_play.policies.common.goal_config.GoalConditionedConfig`. Defaults are the paper size
(2 x 2048 LSTM decoder, 10 mixture components); ``configs/train_gcbc_cpu.json`` holds the CPU size.
"""

from __future__ import annotations

from dataclasses import dataclass

from lerobot.configs import PreTrainedConfig

# Importing the goal processor registers its steps wherever the config is known (e.g. lerobot-eval).
from lerobot_play.policies.common import goal_processor  # noqa: F401
from lerobot_play.policies.common.goal_config import GoalConditionedConfig


@PreTrainedConfig.register_subclass("gcbc")
@dataclass
class GCBCConfig(GoalConditionedConfig):
    """GCBC: pi(a_t | s_t, s_g), a recurrent decoder over the state and the hindsight goal."""
