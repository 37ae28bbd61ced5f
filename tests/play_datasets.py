"""Tiny real LeRobotDatasets for the policy tests (a uniquely named module next to the root conftest, so
importable from any test dir)."""

from pathlib import Path

import numpy as np

from lerobot_play.datasets.features import (
    ACTION,
    ACTION_DIM,
    ENV_DIM,
    FPS,
    OBS_BLOCK_ROTATION,
    OBS_ENV_STATE,
    OBS_STATE,
    SOURCE_KEY,
    STATE_DIM,
    dataset_features,
)

EPISODE_LENGTHS = (5, 40, 70, 90)
"""Short, medium and long episodes: windows get cut at episode ends."""


def write_play_dataset(
    root: Path,
    episode_lengths=EPISODE_LENGTHS,
    seed: int = 0,
    features=None,
    sources=None,
    repo_id: str = "local/policy_test",
) -> Path:
    """A play dataset whose frames encode where they come from.

    ``observation.state[0]`` is the absolute frame index and ``observation.environment_state[0]`` the
    episode index (so tests can see what a window gathered); the other dims and the actions are smooth
    random walks, the actions being a deterministic function of the state so a model can learn them.
    ``sources`` gives each episode's source (default: all ``"human"``). With ``observation.block_rotation``
    among the ``features`` it is written as the play writer writes it (from the environment state's angles).
    """
    from lerobot.datasets import LeRobotDataset

    from lerobot_play.envs.playroom.state import block_rotation_feature

    rng = np.random.default_rng(seed)
    features = features or dataset_features()
    sources = sources or ["human"] * len(episode_lengths)
    ds = LeRobotDataset.create(repo_id, FPS, features, root=root, use_videos=False)
    frame = 0
    state_dim = features[OBS_STATE]["shape"][0] if OBS_STATE in features else STATE_DIM
    env_dim = features[OBS_ENV_STATE]["shape"][0] if OBS_ENV_STATE in features else ENV_DIM
    for episode, (length, source) in enumerate(zip(episode_lengths, sources, strict=True)):
        walk = np.cumsum(rng.normal(0.0, 0.05, (length, state_dim + env_dim)), axis=0)
        for t in range(length):
            state = walk[t, :state_dim].astype(np.float32)
            env = walk[t, state_dim:].astype(np.float32)
            state[0], env[0] = frame, episode
            action = np.tanh(np.sin(3.0 * walk[t, 1 : 1 + ACTION_DIM] + t / 7.0)).astype(np.float32)
            values = {OBS_STATE: state, OBS_ENV_STATE: env, ACTION: action}
            if OBS_BLOCK_ROTATION in features:
                values[OBS_BLOCK_ROTATION] = block_rotation_feature(env)
            row = {key: values[key] for key in features if key in values}
            if SOURCE_KEY in features:
                row[SOURCE_KEY] = source
            ds.add_frame({**row, "task": "play"})
            frame += 1
        ds.save_episode()
    ds.finalize()
    return root
