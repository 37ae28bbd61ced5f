"""The Playroom env package (MuJoCo). Import :mod:`.env` for :class:`PlayroomEnv` (it imports mujoco)."""
