"""Environments: the Playroom (MuJoCo), registered with gymnasium and as LeRobot env type ``playroom``.

Importing this package registers the gym id ``lerobot_play/Playroom-v0`` (string entry point: mujoco is
imported only when an env is made) and the ``playroom`` LeRobot env config.
"""

import gymnasium as gym

from lerobot_play.envs.playroom import config  # noqa: F401  (registers the "playroom" EnvConfig)

if config.GYM_ID not in gym.registry:
    gym.register(id=config.GYM_ID, entry_point="lerobot_play.envs.playroom.env:PlayroomEnv")
