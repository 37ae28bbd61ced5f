"""lerobot-play: "Learning to Play by Imitating Humans" as a LeRobot plugin.

Importing this package only registers configs with LeRobot and gymnasium (the ``playroom`` env, the
policies, the simulated robot and teleoperator); heavy modules (mujoco, torch models) load lazily.
"""

from lerobot_play import envs, policies, robots, teleoperators  # noqa: F401  (registration)

__version__ = "0.1.0"
