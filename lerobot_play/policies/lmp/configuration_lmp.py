"""Configuration of LMP (Latent Motor Plans, Lynch et al. 2019), the goal-conditioned play learner.

Registered with LeRobot as policy type ``lmp`` (``lerobot-train --policy.type=lmp``). The defaults are
the **paper size** (latent 256, 10 mixture components, 2048-unit layers: about 100 M parameters, GPU
territory); ``configs/train_lmp_cpu.json`` holds the CPU size. The shared fields (goal, decoder,
windows, acting, optimizer) are documented on
:class:`~lerobot_play.policies.common.goal_config.GoalConditionedConfig`.
"""

from __future__ import annotations

from dataclasses import dataclass

from lerobot.configs import PreTrainedConfig

# Importing the goal processor registers its steps wherever the config is known (e.g. lerobot-eval).
from lerobot_play.config_checks import config_check
from lerobot_play.policies.common import goal_processor  # noqa: F401
from lerobot_play.policies.common.goal_config import GoalConditionedConfig

PLAN_SELECTIONS = ("sample", "mean")
"""How the acting plan z is drawn from the prior: a random draw (paper) or its mean."""


@PreTrainedConfig.register_subclass("lmp")
@dataclass
class LMPConfig(GoalConditionedConfig):
    """LMP: plan recognition (posterior), plan proposal (prior), and a plan-conditioned decoder.

    Args:
        latent_dim: width of the latent plan z (paper-size: 256).
        posterior_num_layers: layers of the bidirectional plan-recognition RNN over the window's states
            and actions (paper-size: 1).
        posterior_hidden_size: units per direction of the plan-recognition RNN (paper-size: 2048).
        prior_num_layers: hidden layers of the plan-proposal MLP on (first state, goal) (paper-size: 4).
        prior_hidden_size: units per plan-proposal layer (paper-size: 2048).
        kl_beta: weight of KL(posterior || prior) in the loss (LfP: 0.01; beta < 1 avoids posterior
            collapse).
        kl_warmup_steps: optimizer steps over which the KL weight ramps linearly from 0 to ``kl_beta``
            (0: no warm-up). Counted by the policy's ``update()`` hook, saved with the weights.
        plan_selection: acting: ``"sample"`` z from the prior (paper) or take its ``"mean"``.
    """

    latent_dim: int = 256
    posterior_num_layers: int = 1
    posterior_hidden_size: int = 2048
    prior_num_layers: int = 4
    prior_hidden_size: int = 2048
    kl_beta: float = 0.01
    kl_warmup_steps: int = 0
    plan_selection: str = "sample"

    @config_check
    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("latent_dim", "posterior_num_layers", "posterior_hidden_size", "prior_hidden_size"):
            self._check(name, getattr(self, name) >= 1, ">= 1")
        self._check("prior_num_layers", self.prior_num_layers >= 0, ">= 0")
        self._check("kl_beta", self.kl_beta >= 0, ">= 0")
        self._check("kl_warmup_steps", self.kl_warmup_steps >= 0, ">= 0")
        self._check_choice("plan_selection", self.plan_selection, PLAN_SELECTIONS)
