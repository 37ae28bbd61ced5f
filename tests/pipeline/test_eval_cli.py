"""The eval wrapper passes every flag to stock lerobot-eval and only sets the rendered-episode count."""

import pytest

from lerobot_play.pipeline.eval_cli import split_args


def test_split_args_keeps_lerobot_eval_flags_in_order():
    render, rest = split_args(["--env.type=playroom", "--render_episodes=3", "--eval.n_episodes=2"])
    assert render == 3 and rest == ["--env.type=playroom", "--eval.n_episodes=2"]
    assert split_args(["--policy.path=x"]) == (0, ["--policy.path=x"])


def test_split_args_rejects_bad_counts():
    with pytest.raises(ValueError, match="render_episodes='-1'"):
        split_args(["--render_episodes=-1"])
