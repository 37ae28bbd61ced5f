"""The third-party dataset checkers on recorded play: lerobot-doctor finds no failure, and lerobot-lint's
errors are only the false positives that docs/lerobot.md explains for a delta-action end-effector dataset;
the end-effector angles (dims 3-5) neither wrap nor jump."""

from __future__ import annotations

import json

from stock_cli import BIN, run_cli

from lerobot_play.datasets import features as F

STATE_DIMS = {str(i) for i in range(8)}
LINT_FALSE_POSITIVE_ERRORS = {("DEAD_JOINT", dim) for dim in STATE_DIMS} | {
    (check, finger) for check in ("DISCONTINUITY", "JITTER") for finger in ("6", "7")
}
"""lelint reads observation.state as joints: a pose dim that an episode hardly moves is "dead", and a finger
closing 1 cm in a frame is a "jump" measured against the episode's small finger range."""
EE_ANGLE_DIMS = ("3", "4", "5")
"""ee_roll, ee_pitch, ee_yaw: continuous in play (``playroom-obs-v2``)."""
EE_ANGLE_JUMP = 0.1
"""A frame-to-frame step of an EE angle that would be a real jump (rad); play's largest is under 0.1. lelint
flags a DISCONTINUITY by the step's share of the episode's own range, so a wrist that stays level for a
whole episode (a range of a few mrad) can draw one for a 3 mrad step: that is the fingers' false positive."""


def _doctor(root) -> dict:
    out = run_cli([str(BIN / "lerobot-doctor"), "check", str(root), "--json"])
    return json.loads(out.stdout[out.stdout.index("{") :])


def test_lerobot_doctor_finds_no_failure(recorded_play, tmp_path):
    report = _doctor(recorded_play)
    assert report["total_episodes"] >= 3
    assert {check["severity"] for check in report["checks"]} <= {"PASS", "WARN"}
    rotation = [
        m["message"]
        for check in report["checks"]
        for m in check["messages"]
        if F.OBS_BLOCK_ROTATION in m["message"]
    ]  # a tilted block is rare in play, as its Euler angles' extremes are (docs/lerobot.md)
    assert all("extreme outlier" in message for message in rotation), rotation


def test_lerobot_doctor_takes_a_dataset_written_without_the_block_rotation(recorded_play, tmp_path):
    from lerobot.datasets import LeRobotDataset
    from lerobot.datasets.dataset_tools import remove_feature

    old = tmp_path / "old"
    remove_feature(LeRobotDataset("local/play", root=recorded_play), F.OBS_BLOCK_ROTATION, output_dir=old)
    report = _doctor(old)
    assert report["total_episodes"] >= 3
    assert {check["severity"] for check in report["checks"]} <= {"PASS", "WARN"}


def test_lerobot_lint_errors_are_the_documented_ones(recorded_play, tmp_path):
    path = tmp_path / "lint.json"
    run_cli(
        [str(BIN / "lelint"), "check", str(recorded_play), f"--json={path}", "--fail-on=info"], check=False
    )
    findings = json.loads(path.read_text())["findings"]
    errors = [f for f in findings if f["severity"] == "error"]
    ee = [f for f in errors if f["check"] in ("DISCONTINUITY", "JITTER") and str(f["joint"]) in EE_ANGLE_DIMS]
    assert all(f["check"] == "DISCONTINUITY" and abs(f["data"]["delta"]) < EE_ANGLE_JUMP for f in ee), ee
    others = {(f["check"], str(f["joint"])) for f in errors if f not in ee}
    assert others <= LINT_FALSE_POSITIVE_ERRORS, others
    assert any(f["check"] == "ACTION_STATE_DIVERGENCE" for f in findings)  # the checker did read the data
