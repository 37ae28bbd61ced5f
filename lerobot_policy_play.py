"""Discovery shim: LeRobot's CLIs import installed distributions named ``lerobot_policy_*``.

Importing this module registers the ``playroom`` env, the ``play_bc``/``lmp``/``gcbc`` policies and the
simulated robot/teleoperator with LeRobot. All code lives in :mod:`lerobot_play`.
"""

import lerobot_play  # noqa: F401
