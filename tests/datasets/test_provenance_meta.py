"""Provenance where people look: the predicate and observation-convention stamps in meta/info.json, the run
log, true episode seeds."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

import lerobot_play
from lerobot_play.datasets import human_play
from lerobot_play.datasets.features import OBS_CONVENTION_VERSION
from lerobot_play.datasets.provenance import OBS_CONVENTION_VERSION_KEY, PREDICATE_VERSION_KEY, RUNS_FILE
from lerobot_play.datasets.writer import EPISODE_SEED_KEY, PlayDatasetWriter
from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION


def _write(root: Path, episodes: int, resume: bool = False, seed: int = 5) -> None:
    with PlayDatasetWriter(root, producer="unit", resume=resume, provenance={"seed": seed}) as writer:
        for ep in range(episodes):
            writer.start_episode(seed=ep)
            for i in range(4):
                writer.add_frame(np.full(8, i), np.zeros(11), np.zeros(8))
            writer.save_episode()


def _info(root: Path) -> dict:
    return json.loads((root / "meta" / "info.json").read_text())


def test_info_json_carries_the_predicate_version_and_the_run_log_the_rest(tmp_path):
    root = tmp_path / "play"
    _write(root, episodes=2)
    _write(root, episodes=1, resume=True, seed=6)
    assert _info(root)["features"]["producer"]["info"][PREDICATE_VERSION_KEY] == PREDICATE_VERSION
    runs = json.loads((root / RUNS_FILE).read_text())["runs"]
    assert [(r["seed"], r["first_episode"], r["episodes"]) for r in runs] == [(5, 0, 2), (6, 2, 1)]
    run = runs[0]
    assert run["lerobot_play_version"] == lerobot_play.__version__ and "git_commit" in run
    assert run["mujoco_version"] == mujoco.__version__ and run["numerics"] in ("native", "portable")
    assert run["predicate_version"] == PREDICATE_VERSION and run["producer"] == "unit" and run["command"]


def test_the_stamp_survives_stock_delete_episodes(tmp_path):
    from lerobot.datasets import LeRobotDataset
    from lerobot.datasets.dataset_tools import delete_episodes

    _write(tmp_path / "play", episodes=2)
    delete_episodes(LeRobotDataset("local/play", root=tmp_path / "play"), [0], tmp_path / "cut", "local/cut")
    assert _info(tmp_path / "cut")["features"]["producer"]["info"][PREDICATE_VERSION_KEY] == PREDICATE_VERSION


def test_resume_refuses_another_predicate_version(tmp_path):
    root = tmp_path / "play"
    _write(root, episodes=1)
    info = _info(root)
    info["features"]["producer"]["info"][PREDICATE_VERSION_KEY] = "playroom-predicates-v1"
    (root / "meta" / "info.json").write_text(json.dumps(info, indent=4))
    with pytest.raises(ValueError, match="predicate_version='playroom-predicates-v1', expected"):
        PlayDatasetWriter(root, producer="unit", resume=True)


def test_play_stats_refuses_a_dataset_of_another_predicate_version(tmp_path):
    from lerobot_play.scripts import play_stats

    root = tmp_path / "play"
    _write(root, episodes=1)
    info = _info(root)
    info["features"]["producer"]["info"][PREDICATE_VERSION_KEY] = "playroom-predicates-v1"
    (root / "meta" / "info.json").write_text(json.dumps(info, indent=4))
    with pytest.raises(
        SystemExit, match=r"play-stats: .*predicate_version='playroom-predicates-v1', expected"
    ):
        play_stats.main([str(root)])


class _StillOperator:
    """Holds still and starts a new behaviour every step (so every episode ends on time)."""

    new_behaviour = True

    def reset(self, agent_pos, env_state) -> None:
        pass

    def act(self, agent_pos, env_state) -> np.ndarray:
        return np.zeros(8, dtype=np.float32)


def test_each_episode_records_the_seed_of_its_own_scene_reset(tmp_path, monkeypatch):
    resets: list[int] = []
    real_reset = human_play._reset
    monkeypatch.setattr(
        human_play, "_reset", lambda env, op, s: (resets.append(s), real_reset(env, op, s))[1]
    )
    monkeypatch.setattr(human_play.StuckWatch, "stuck", lambda self: "stuck (test)")  # reset after each
    root = tmp_path / "play"
    with PlayDatasetWriter(root, producer="unit") as writer:
        human_play.record_play(writer, 3 * 5, 5, seed=0, operator_factory=lambda s: _StillOperator())
    from lerobot_play.rollout.columns import read_columns

    cols = read_columns(root, (EPISODE_SEED_KEY, "episode_index"))
    seeds = [int(cols[EPISODE_SEED_KEY][cols["episode_index"] == e][0]) for e in range(3)]
    assert seeds == resets[:3] and len(set(seeds)) == 3


def test_info_json_carries_the_obs_convention_version(tmp_path):
    root = tmp_path / "play"
    _write(root, episodes=1)
    assert _info(root)["features"]["producer"]["info"][OBS_CONVENTION_VERSION_KEY] == OBS_CONVENTION_VERSION
    run = json.loads((root / RUNS_FILE).read_text())["runs"][0]
    assert run["obs_convention_version"] == OBS_CONVENTION_VERSION


def _stamp_v1(root: Path) -> None:
    """A dataset as recorded before the convention stamp: the predicate stamp only (the v1 EE angles)."""
    info = _info(root)
    del info["features"]["producer"]["info"][OBS_CONVENTION_VERSION_KEY]
    (root / "meta" / "info.json").write_text(json.dumps(info, indent=4))


def test_resume_refuses_another_obs_convention(tmp_path):
    root = tmp_path / "play"
    _write(root, episodes=1)
    _stamp_v1(root)
    with pytest.raises(ValueError, match="obs_convention_version='playroom-obs-v1', expected"):
        PlayDatasetWriter(root, producer="unit", resume=True)


def test_play_stats_refuses_a_dataset_of_another_obs_convention(tmp_path):
    from lerobot_play.scripts import play_stats

    root = tmp_path / "play"
    _write(root, episodes=1)
    _stamp_v1(root)
    with pytest.raises(SystemExit, match=r"play-stats: .*obs_convention_version='playroom-obs-v1', expected"):
        play_stats.main([str(root)])


def test_resume_refusal_names_the_file_and_the_way_out_and_changes_nothing(tmp_path):
    import hashlib

    root = tmp_path / "play"
    _write(root, episodes=1)
    _stamp_v1(root)
    digest = {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(root.rglob("*")) if p.is_file()}
    with pytest.raises(ValueError) as err:
        PlayDatasetWriter(root, producer="unit", resume=True)
    assert str(err.value) == (
        f"cannot resume {root}: meta/info.json (features.producer.info) has "
        "obs_convention_version='playroom-obs-v1', expected 'playroom-obs-v2' (its end-effector angles are "
        "composed differently, docs/playroom.md); nothing was changed. Record into a new directory; datasets "
        "are not converted (make-suite --convert is for suites and chains): re-record it (its commands are in "
        "meta/provenance.json where it has one) or use the lerobot-play version that recorded it"
    )
    after = {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(root.rglob("*")) if p.is_file()}
    assert after == digest and sorted(p.name for p in tmp_path.iterdir()) == ["play"]  # no live copy, no lock


def test_training_refuses_an_obs_v1_dataset_in_one_line(tmp_path, monkeypatch):
    from lerobot.datasets import LeRobotDatasetMetadata

    from lerobot_play import config_checks
    from lerobot_play.policies.common.training_table import load_frame_table
    from lerobot_play.policies.play_bc import PlayBCConfig

    root = tmp_path / "play"
    _write(root, episodes=1)
    _stamp_v1(root)
    meta = LeRobotDatasetMetadata("local/play", root=root)
    line = (
        f"{root}: meta/info.json (features.producer.info) has obs_convention_version='playroom-obs-v1', "
        "expected 'playroom-obs-v2' (its end-effector angles are composed differently, docs/playroom.md); "
        "training play_bc takes this version's data only; datasets are not converted (make-suite --convert is "
        "for suites and chains): re-record it (its commands are in meta/provenance.json where it has one) or "
        "use the lerobot-play version that recorded it"
    )
    with pytest.raises(ValueError) as err:
        load_frame_table(PlayBCConfig(push_to_hub=False), meta, meta.stats)
    assert str(err.value) == line
    monkeypatch.setattr(config_checks, "_exit_on_failure", True)  # as under lerobot-train
    with pytest.raises(SystemExit) as stop:
        load_frame_table(PlayBCConfig(push_to_hub=False), meta, meta.stats)
    assert stop.value.code == f"error: {line}"


def test_stock_merge_refuses_an_obs_v1_and_an_obs_v2_dataset(tmp_path):
    """``lerobot-edit-dataset --operation.type=merge`` (which loads no plugin) stops in LeRobot's own feature
    check, with its long ``Same features is expected`` line, before writing anything."""
    from lerobot.datasets import LeRobotDataset
    from lerobot.datasets.dataset_tools import merge_datasets

    _write(tmp_path / "v1", episodes=1)
    _stamp_v1(tmp_path / "v1")
    _write(tmp_path / "v2", episodes=1)
    sources = [LeRobotDataset(f"local/{n}", root=tmp_path / n) for n in ("v1", "v2")]
    with pytest.raises(ValueError, match="^Same features is expected, but got features="):
        merge_datasets(sources, output_repo_id="local/merged", output_dir=tmp_path / "merged")
    assert not (tmp_path / "merged" / "meta" / "info.json").exists()


def test_a_stock_recording_stamp_is_read_from_observation_state():
    from lerobot_play.datasets.provenance import stamp_mismatch, stored_obs_convention_version

    features = {
        "observation.state": {"dtype": "float32", "shape": [19], "info": {PREDICATE_VERSION_KEY: "p"}}
    }
    assert stored_obs_convention_version({"features": features}) == "playroom-obs-v1"
    assert stamp_mismatch(features).startswith(
        "meta/info.json (features.observation.state.info) has predicate_version='p', expected"
    )
