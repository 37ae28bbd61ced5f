"""A stock ``lerobot-record`` dataset of ``playroom_sim`` carries the play writer's provenance, and a resume
onto one of other versions is refused in one line (real ``lerobot-record`` runs)."""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import mujoco
import pytest

import lerobot_play
from lerobot_play.datasets.features import (
    BLOCK_ROTATION_NAMES,
    FULL_STATE_NAMES,
    OBS_CONVENTION_VERSION,
    OBS_STATE,
)
from lerobot_play.datasets.provenance import OBS_CONVENTION_VERSION_KEY, PREDICATE_VERSION_KEY, RUNS_FILE
from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION
from lerobot_play.operators.play_operator import PRODUCER

RECORD_FLAGS = [
    "--robot.type=playroom_sim", "--teleop.type=play_operator", "--teleop.seed=4",
    "--dataset.repo_id=local/rec", "--dataset.single_task=play", "--dataset.fps=30",
    "--dataset.episode_time_s=1", "--dataset.reset_time_s=0", "--dataset.num_episodes=1",
    "--dataset.push_to_hub=false", "--dataset.video=false", "--display_data=false", "--play_sounds=false",
]  # fmt: skip
# Stock `lerobot-record --resume=true` runs LeRobot's feature check, which needs the optional `deepdiff`
# (lerobot[deepdiff-dep]). Where it is missing, the resume runs the same stock `record()` with only that
# check replaced (it ignores every feature's `info`, so it would pass these datasets anyway).
_STUB_DEEPDIFF_CHECK = (
    "import sys; import lerobot.scripts.lerobot_record as r; "
    "r.sanity_check_dataset_robot_compatibility = lambda *a: None; sys.argv[0] = 'lerobot-record'; r.main()"
)


def _record(root: Path, *extra: str, resume: bool = False) -> subprocess.CompletedProcess:
    if resume and importlib.util.find_spec("deepdiff") is None:
        head = [sys.executable, "-c", _STUB_DEEPDIFF_CHECK]
    else:
        head = [str(Path(sys.executable).with_name("lerobot-record"))]
    cmd = [*head, *RECORD_FLAGS, f"--dataset.root={root}", *extra, *(["--resume=true"] if resume else [])]
    env = {**os.environ, "HF_HUB_OFFLINE": "1", "OMP_NUM_THREADS": "1"}
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180, env=env)


def _info(root: Path) -> dict:
    return json.loads((root / "meta" / "info.json").read_text())


def _runs(root: Path) -> list[dict]:
    return json.loads((root / RUNS_FILE).read_text())["runs"]


def _digest(root: Path) -> dict[str, str]:
    return {
        p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(root.rglob("*"))
        if p.is_file()
    }


@pytest.fixture(scope="module")
def stock_recording(tmp_path_factory) -> Path:
    """One episode recorded by the real ``lerobot-record`` console script (read-only; copy to change)."""
    root = tmp_path_factory.mktemp("stock") / "rec"
    out = _record(root, "--robot.seed=1")
    assert out.returncode == 0, out.stderr[-3000:]
    return root


def test_stock_recording_is_stamped_like_the_play_writer(stock_recording):
    stamp = _info(stock_recording)["features"][OBS_STATE]["info"]
    assert stamp == {
        PREDICATE_VERSION_KEY: PREDICATE_VERSION,
        OBS_CONVENTION_VERSION_KEY: OBS_CONVENTION_VERSION,
    }
    [run] = _runs(stock_recording)
    assert run["command"].startswith("lerobot-record ") and "--robot.seed=1" in run["command"]
    assert run["lerobot_play_version"] == lerobot_play.__version__ and "git_commit" in run
    assert run["mujoco_version"] == mujoco.__version__ and run["numerics"] in ("native", "portable")
    assert run["predicate_version"] == PREDICATE_VERSION
    assert run["obs_convention_version"] == OBS_CONVENTION_VERSION
    assert (run["recorder"], run["robot"], run["seed"]) == ("lerobot-record", "playroom_sim", 1)
    assert (run["operator"], run["producer"], run["operator_seed"]) == ("play_operator", PRODUCER, 4)
    assert (run["first_episode"], run["episodes"]) == (0, 1)


def test_stock_resume_logs_its_run_and_keeps_the_stamp(stock_recording, tmp_path):
    from lerobot.datasets import LeRobotDataset

    root = tmp_path / "rec"
    shutil.copytree(stock_recording, root)
    out = _record(root, "--robot.seed=2", resume=True)
    assert out.returncode == 0, out.stderr[-3000:]
    assert LeRobotDataset("local/rec", root=root).num_episodes == 2
    assert [(r["seed"], r["first_episode"], r["episodes"]) for r in _runs(root)] == [(1, 0, 1), (2, 1, 1)]
    assert _info(root)["features"][OBS_STATE]["info"][OBS_CONVENTION_VERSION_KEY] == OBS_CONVENTION_VERSION


def test_stock_resume_of_an_obs_v1_recording_is_refused_in_one_line(stock_recording, tmp_path):
    root = tmp_path / "rec"
    shutil.copytree(stock_recording, root)
    info = _info(root)
    del info["features"][OBS_STATE]["info"][OBS_CONVENTION_VERSION_KEY]  # as stamped before obs-v2
    (root / "meta" / "info.json").write_text(json.dumps(info, indent=4))
    before = _digest(root)
    out = _record(root, resume=True)
    assert out.returncode == 1
    assert out.stderr.strip().splitlines()[-1] == (
        f"error: cannot resume {root}: meta/info.json (features.observation.state.info) has "
        "obs_convention_version='playroom-obs-v1', expected 'playroom-obs-v2' (its end-effector angles are "
        "composed differently, docs/playroom.md); nothing was changed. Record into a new directory; datasets "
        "are not converted (make-suite --convert is for suites and chains): re-record it (its commands are in "
        "meta/provenance.json where it has one) or use the lerobot-play version that recorded it"
    )
    assert "Traceback" not in out.stderr
    assert _digest(root) == before


def test_stock_resume_of_a_recording_without_the_block_rotation_is_refused_in_one_line(
    stock_recording, tmp_path
):
    root = tmp_path / "rec"
    shutil.copytree(stock_recording, root)
    info = _info(root)
    state = info["features"][OBS_STATE]
    assert state["names"] == list(FULL_STATE_NAMES + BLOCK_ROTATION_NAMES)
    state["names"], state["shape"] = list(FULL_STATE_NAMES), [len(FULL_STATE_NAMES)]  # as recorded before it
    (root / "meta" / "info.json").write_text(json.dumps(info, indent=4))
    before = _digest(root)
    out = _record(root, resume=True)
    assert out.returncode == 1
    assert out.stderr.strip().splitlines()[-1] == (
        f"error: cannot resume {root}: its observation.state has the 19 dims of the 19-D state only (recorded "
        "before playroom_sim recorded the block rotation, block_r00 ... block_r21); playroom_sim records the 25 "
        "dims ee_x ... block_r21; nothing was changed. Record into a new --dataset.root"
    )
    assert "Traceback" not in out.stderr and "compatibility check" not in out.stderr  # before LeRobot's own
    assert _digest(root) == before
