"""The end-effector perturbation reset option: bounded offset, determinism, goal and scene unchanged, and 0
is exactly today's reset."""

import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom.env import PlayroomEnv

RADIUS = 0.3  # m
TRACKING_SLACK = 0.01  # m: the achieved offset may exceed the drawn one by the controller's tracking error


@pytest.fixture(scope="module")
def instance():
    env = PlayroomEnv(task="push_red")
    env.reset(seed=3)
    return env.make_instance(goal=np.linspace(-0.1, 0.1, F.FULL_STATE_DIM))


def test_offset_is_bounded_and_the_goal_and_scene_are_unchanged(instance):
    plain = PlayroomEnv(task="push_red", instances=[instance])
    perturbed = PlayroomEnv(task="push_red", instances=[instance], ee_perturbation_m=RADIUS)
    norms = []
    for seed in range(5):
        obs0, info0 = plain.reset(seed=seed)
        obs, info = perturbed.reset(seed=seed)
        norm = float(np.linalg.norm(info["ee_offset"]))
        norms.append(norm)
        assert norm <= RADIUS + TRACKING_SLACK
        np.testing.assert_allclose(
            obs[F.ENV_KEY_STATE][:3] - obs0[F.ENV_KEY_STATE][:3], info["ee_offset"], atol=2e-3
        )
        np.testing.assert_array_equal(obs[F.ENV_KEY_GOAL], instance.goal.astype(np.float32))
        np.testing.assert_allclose(obs[F.ENV_KEY_ENV_STATE][6:], obs0[F.ENV_KEY_ENV_STATE][6:], atol=2e-3)
        np.testing.assert_allclose(obs[F.ENV_KEY_ENV_STATE][:3], obs0[F.ENV_KEY_ENV_STATE][:3], atol=2e-3)
        assert not info0["ee_offset"].any()
    assert max(norms) > 0.05  # it really moves the hand


def test_same_seed_same_perturbation_and_trajectory(instance):
    a = PlayroomEnv(task="push_red", instances=[instance], ee_perturbation_m=RADIUS)
    b = PlayroomEnv(task="push_red", instances=[instance], ee_perturbation_m=RADIUS)
    for env in (a, b):
        env.reset(seed=11)
    np.testing.assert_array_equal(a.ee_offset, b.ee_offset)
    action = np.full(F.ACTION_DIM, 0.003, dtype=np.float32)
    for _ in range(3):
        oa, *_ = a.step(action)
        ob, *_ = b.step(action)
    np.testing.assert_array_equal(oa[F.ENV_KEY_STATE], ob[F.ENV_KEY_STATE])
    a.reset(seed=12)
    assert not np.array_equal(a.ee_offset, b.ee_offset)


@pytest.mark.parametrize("arm", ["start", "neutral"])
def test_zero_is_identical_to_the_default_reset(instance, arm):
    default = PlayroomEnv(task="push_red", instances=[instance], reset_mode=arm)
    zero = PlayroomEnv(task="push_red", instances=[instance], reset_mode=arm, ee_perturbation_m=0.0)
    o1, _ = default.reset(seed=4)
    o2, info = zero.reset(seed=4)
    np.testing.assert_array_equal(default.physics.get_state(), zero.physics.get_state())
    for key in o1:
        np.testing.assert_array_equal(o1[key], o2[key])
    assert info["ee_offset"].tolist() == [0.0, 0.0, 0.0]


def test_neutral_arm_is_perturbed_after_it_is_placed(instance):
    env = PlayroomEnv(task="push_red", instances=[instance], reset_mode="neutral", ee_perturbation_m=RADIUS)
    obs, info = env.reset(seed=2)
    from lerobot_play.envs.playroom.layout import HOME_EE_POS

    np.testing.assert_allclose(obs[F.ENV_KEY_STATE][:3] - HOME_EE_POS, info["ee_offset"], atol=5e-3)


@pytest.mark.parametrize("bad", [-0.1, 2.0, "0.2"])
def test_bad_radius_names_the_field(bad):
    with pytest.raises(ValueError, match="ee_perturbation_m"):
        PlayroomEnv(task="push_red", ee_perturbation_m=bad)
