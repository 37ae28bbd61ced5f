"""Push and pull LeRobot datasets and policy checkpoints to the Hugging Face Hub or a Hub mirror.

``push`` / ``pull`` are the library API; ``lerobot-play hub push|pull --key=value ...`` is the CLI
(:mod:`lerobot_play.scripts.hub`). See ``docs/hub.md`` for the endpoint rules, and what happens with mirrors
(card validation, Xet).
"""

from lerobot_play.hub.endpoint import HubInputError, is_public_endpoint, resolve_endpoint
from lerobot_play.hub.pull import PullResult, pull
from lerobot_play.hub.push import HubPushError, PushResult, push

__all__ = [
    "HubInputError",
    "HubPushError",
    "PullResult",
    "PushResult",
    "is_public_endpoint",
    "pull",
    "push",
    "resolve_endpoint",
]
