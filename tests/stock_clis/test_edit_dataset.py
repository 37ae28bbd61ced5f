"""Stock ``lerobot-edit-dataset`` on recorded play: delete episodes, split and merge keep the play columns."""

from __future__ import annotations

import numpy as np
from stock_cli import BIN, run_cli

from lerobot_play.datasets import features as F

EDIT = str(BIN / "lerobot-edit-dataset")
REPO = "local/recorded_play"


def _load(root, repo_id=REPO):
    from lerobot.datasets import LeRobotDataset

    return LeRobotDataset(repo_id, root=root)


def _column(ds, key) -> np.ndarray:
    return np.asarray(ds.hf_dataset.with_format(None).data.table.column(key).to_pylist())


def test_delete_split_and_merge_round_trip(recorded_play, tmp_path):
    source = _load(recorded_play)
    lengths = [int(n) for n in source.meta.episodes["length"]]
    assert len(lengths) >= 3
    run_cli(
        [
            EDIT,
            f"--repo_id={REPO}",
            f"--root={recorded_play}",
            "--new_repo_id=local/pruned",
            f"--new_root={tmp_path / 'pruned'}",
            "--operation.type=delete_episodes",
            "--operation.episode_indices=[0]",
        ]
    )
    pruned = _load(tmp_path / "pruned", "local/pruned")
    assert pruned.num_episodes == len(lengths) - 1 and pruned.num_frames == sum(lengths[1:])
    np.testing.assert_array_equal(_column(pruned, F.OBS_STATE), _column(source, F.OBS_STATE)[lengths[0] :])

    run_cli(
        [
            EDIT,
            f"--repo_id={REPO}",
            f"--root={recorded_play}",
            f"--new_root={tmp_path / 'split'}",
            "--operation.type=split",
            '--operation.splits={"first": [0], "rest": ' + str(list(range(1, len(lengths)))) + "}",
        ]
    )
    first, rest = (_load(tmp_path / "split" / name, f"{REPO}_{name}") for name in ("first", "rest"))
    assert (first.num_frames, rest.num_frames) == (lengths[0], sum(lengths[1:]))

    run_cli(
        [
            EDIT,
            "--new_repo_id=local/merged",
            f"--new_root={tmp_path / 'merged'}",
            "--operation.type=merge",
            f"--operation.repo_ids=['{REPO}_first', '{REPO}_rest']",
            f"--operation.roots=['{tmp_path / 'split' / 'first'}', '{tmp_path / 'split' / 'rest'}']",
        ]
    )
    merged = _load(tmp_path / "merged", "local/merged")
    assert merged.num_episodes == len(lengths) and merged.num_frames == sum(lengths)
    for key in (
        F.OBS_STATE,
        F.OBS_ENV_STATE,
        F.OBS_BLOCK_ROTATION,
        F.ACTION,
        F.SOURCE_KEY,
        F.EPISODE_SEED_KEY,
    ):
        np.testing.assert_array_equal(_column(merged, key), _column(source, key), err_msg=key)
