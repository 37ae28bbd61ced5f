"""Recorded, cloned and random play share one schema (stock ``merge`` needs identical features), with the
``behaviour`` / ``attempt_index`` columns: the operator's behaviours in recorded play, the producer kind and
-1 in cloned and random play; each writes ``observation.block_rotation`` from its environment state."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F
from lerobot_play.datasets.cloned_play import CloneConfig, PolicyRef, generate_cloned_play
from lerobot_play.datasets.random_play import RandomPlayConfig, generate_random_play
from lerobot_play.envs.playroom.state import block_rotation_feature
from lerobot_play.envs.playroom.tasks import TASK_NAMES
from lerobot_play.rollout.columns import read_columns

EPISODES = 2
EPISODE_SECONDS = 0.5


def _rollouts(tmp_path: Path, tiny_policy: Path, human_root: Path) -> dict[str, Path]:
    common = {
        "hours": EPISODES * EPISODE_SECONDS / 3600,
        "episode_seconds": EPISODE_SECONDS,
        "seed": 3,
        "num_envs": 2,
        "num_workers": 1,
    }
    cloned = generate_cloned_play(
        CloneConfig(
            policy=PolicyRef(path=str(tiny_policy)),
            output_dir=str(tmp_path / "clone"),
            initial_states=str(human_root),
            **common,
        )
    )
    random = generate_random_play(
        RandomPlayConfig(reference=str(human_root), output_dir=str(tmp_path / "random"), **common)
    )
    return {"human": human_root, "cloned": Path(cloned["dataset"]), "random": Path(random["dataset"])}


def test_record_clone_and_random_play_merge_with_their_behaviour_columns(tmp_path, tiny_policy, human_root):
    from lerobot.datasets import LeRobotDatasetMetadata
    from lerobot.datasets.aggregate import aggregate_datasets
    from lerobot.datasets.feature_utils import features_equal_for_merge

    roots = _rollouts(tmp_path, tiny_policy, human_root)
    metas = {kind: LeRobotDatasetMetadata(f"local/{kind}", root=root) for kind, root in roots.items()}
    for kind, meta in metas.items():
        assert features_equal_for_merge(metas["human"].features, meta.features), kind
        assert meta.features[F.BEHAVIOUR_KEY]["dtype"] == "string"
        assert meta.features[F.ATTEMPT_INDEX_KEY]["dtype"] == "int64"
        cols = read_columns(roots[kind], (F.OBS_ENV_STATE, F.OBS_BLOCK_ROTATION))  # every producer writes it
        rotations = np.stack([block_rotation_feature(e) for e in cols[F.OBS_ENV_STATE]])
        np.testing.assert_array_equal(cols[F.OBS_BLOCK_ROTATION], rotations)

    keys = (F.SOURCE_KEY, F.BEHAVIOUR_KEY, F.ATTEMPT_INDEX_KEY)
    human = read_columns(human_root, keys)
    assert set(human[F.BEHAVIOUR_KEY].astype(str)) & set(TASK_NAMES)
    assert (human[F.ATTEMPT_INDEX_KEY] >= 0).all()
    for kind in ("cloned", "random"):
        cols = read_columns(roots[kind], keys)
        assert set(cols[F.BEHAVIOUR_KEY].astype(str)) == {kind}
        assert set(cols[F.ATTEMPT_INDEX_KEY].reshape(-1).tolist()) == {F.NO_ATTEMPT}

    # the stock merge of the recorded play with the rollouts' shards (each a PlayDatasetWriter dataset)
    parts = [human_root, *(tmp_path / kind / "shards" / "shard-00000" for kind in ("clone", "random"))]
    merged = tmp_path / "merged"
    aggregate_datasets([f"local/part{i}" for i in range(3)], "local/merged", roots=parts, aggr_root=merged)
    cols = read_columns(merged, keys)
    sources = cols[F.SOURCE_KEY].astype(str)
    behaviours = cols[F.BEHAVIOUR_KEY].astype(str)
    assert set(behaviours[sources == "cloned"]) == {"cloned"}
    assert set(behaviours[sources == "random"]) == {"random"}
    np.testing.assert_array_equal(
        cols[F.ATTEMPT_INDEX_KEY][sources == "human"].reshape(-1), human[F.ATTEMPT_INDEX_KEY].reshape(-1)
    )
