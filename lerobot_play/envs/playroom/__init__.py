"""The Playroom env package (MuJoCo). Import :mod:`.env` for :class:`PlayroomEnv` (it imports mujoco).

Headless rendering: ``MUJOCO_GL`` defaults to ``egl`` here, before any submodule imports mujoco (set it
yourself, e.g. to ``osmesa`` or ``glfw``, to choose another backend).
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
