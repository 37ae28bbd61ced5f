"""Shared helpers for the Playroom tests: env factory and a tiny waypoint driver for the arm."""

from __future__ import annotations

import pytest
from env_driving import drive_to  # noqa: E402,F401

from lerobot_play.envs.playroom.env import PlayroomEnv


@pytest.fixture(scope="module")
def play_env():
    """One free-play state env shared by a test module (reset it in each test)."""
    env = PlayroomEnv(task=None)
    yield env
    env.close()
