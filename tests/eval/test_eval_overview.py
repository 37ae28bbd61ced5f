"""``eval_cli`` leaves the overview map out of a Playroom eval that renders no video."""

import pytest

from lerobot_play.pipeline.eval_cli import overview_flag

PLAYROOM = ["--env.type=playroom", "--env.task=knock"]


def test_no_video_no_map():
    assert overview_flag(0, PLAYROOM) == [*PLAYROOM, "--env.overview=false"]


def test_videos_and_chosen_settings_keep_the_flags():
    assert overview_flag(2, PLAYROOM) == PLAYROOM
    for flags in ([*PLAYROOM, "--env.overview=true"], [*PLAYROOM, "--env.overview=false"]):
        assert overview_flag(0, flags) == flags
    other = ["--env.type=pusht"]
    assert overview_flag(0, other) == other  # another env has no such field


def test_videos_without_the_map_are_refused():
    with pytest.raises(ValueError, match=r"--env.overview=false: --render_episodes=3"):
        overview_flag(3, [*PLAYROOM, "--env.overview=false"])
    camera = [*PLAYROOM, "--env.obs_type=pixels_state", "--env.overview=false"]
    assert overview_flag(3, camera) == camera  # its videos come from the camera
