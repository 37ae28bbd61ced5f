"""The LMP checkpoints committed under results/goal_recipe/ load from a clean clone and act in the Playroom."""

import json
from pathlib import Path

import numpy as np
import pytest
from draccus.utils import DecodingError
from lerobot.configs.policies import PreTrainedConfig

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.suite import load_suite
from lerobot_play.rollout.actors import PolicyActor

RESULTS = Path(__file__).resolve().parents[2] / "results" / "goal_recipe"
CHECKPOINT = RESULTS / "lmp_cpu" / "pretrained_model"


@pytest.mark.parametrize("name", ["lmp_cpu", "lmp_cpu_6h"])
def test_committed_lmp_checkpoint_acts_from_a_suite_start(name):
    actor = PolicyActor(RESULTS / name / "pretrained_model", types=("lmp",))
    config = actor.policy.config
    assert (config.state_encoding, config.decoder_type, config.action_head) == (
        "continuous",
        "mlp",
        "gaussian",
    )
    assert (config.action_selection, config.plan_selection) == ("mean", "mean")
    instance = load_suite()["push_green"][0]
    env = PlayroomEnv(task="push_green", instances=[instance], max_episode_steps=40, render_mode=None)
    obs, _ = env.reset(seed=0)
    actor.reset(seed=0)
    for _ in range(40):
        action = actor.act_observation(obs)
        assert action.shape == (F.ACTION_DIM,) and np.isfinite(action).all()
        assert (action >= F.ACTION_LOW - 1e-6).all() and (action <= F.ACTION_HIGH + 1e-6).all()
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    env.close()


def test_a_checkpoint_with_the_removed_goal_switches_names_them(tmp_path):
    """Checkpoints saved before ``goal_lookahead`` / ``step_goal_horizon`` were removed (both 0) fail to load
    with an error naming the two fields; deleting the two lines from config.json loads them (docs/lmp.md)."""
    config = json.loads((CHECKPOINT / "config.json").read_text())
    old = tmp_path / "old"
    old.mkdir()
    (old / "config.json").write_text(json.dumps({**config, "goal_lookahead": 0, "step_goal_horizon": 0}))
    with pytest.raises(
        DecodingError, match="`goal_lookahead`, `step_goal_horizon` are not valid for LMPConfig"
    ):
        PreTrainedConfig.from_pretrained(old)
    assert PreTrainedConfig.from_pretrained(CHECKPOINT).type == "lmp"
