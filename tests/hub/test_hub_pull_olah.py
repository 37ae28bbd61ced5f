"""Pull from olah, a real read-only Hub mirror (offline, plain git repos), with the real client."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hub_testlib import DATASET_REPO, MODEL_REPO, N_EPISODES, N_FRAMES, client_env, tree_bytes
from hub_worker import WorkerError


def test_pull_dataset_by_tag_and_branch(hub_client, olah, no_outside_requests, tmp_path):
    tagged = hub_client.pull(repo_id=DATASET_REPO, repo_type="dataset", revision="v3.0",
                             local_dir=str(tmp_path / "v3"), endpoint=olah["url"])  # fmt: skip
    assert tagged.commit_oid == olah["commits"]["dataset"]["v3.0"]
    assert tree_bytes(tmp_path / "v3") == tree_bytes(olah["dataset"])  # NOTES.md came after the tag
    assert tagged.num_files == len(tree_bytes(olah["dataset"]))

    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    ds = LeRobotDataset(DATASET_REPO, root=tmp_path / "v3")
    assert ds.num_episodes == N_EPISODES and len(ds) == N_EPISODES * N_FRAMES
    assert ds[0]["source"] == "human"

    head = hub_client.pull(repo_id=DATASET_REPO, repo_type="dataset", local_dir=str(tmp_path / "main"),
                           endpoint=olah["url"])  # fmt: skip
    assert head.revision == "main" and head.commit_oid == olah["commits"]["dataset"]["main"]
    assert (tmp_path / "main" / "NOTES.md").is_file()


def test_pull_checkpoint_loads_with_stock_config(hub_client, olah, no_outside_requests, tmp_path):
    result = hub_client.pull(repo_id=MODEL_REPO, repo_type="model", revision="v0.1", local_dir=str(tmp_path / "ck"),
                             endpoint=olah["url"])  # fmt: skip
    assert result.commit_oid == olah["commits"]["model"]["v0.1"]
    assert tree_bytes(tmp_path / "ck") == tree_bytes(olah["checkpoint"])

    from lerobot.configs.policies import PreTrainedConfig

    assert PreTrainedConfig.from_pretrained(tmp_path / "ck").type == "act"


def test_console_command_pulls_with_endpoint_from_env(olah, tripwire, tmp_path):
    """`lerobot-play hub pull` as a subprocess; the endpoint comes from HF_ENDPOINT."""
    exe = Path(sys.executable).parent / "lerobot-play"
    env = {**os.environ, **client_env(tripwire.url), "HF_ENDPOINT": olah["url"]}
    before = len(tripwire.requests)
    out = subprocess.run(
        [str(exe), "hub", "pull", f"--repo_id={DATASET_REPO}", "--repo_type=dataset", "--revision=v3.0",
         f"--local_dir={tmp_path / 'cli'}"],
        env=env, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr[-3000:]
    commit = olah["commits"]["dataset"]["v3.0"]
    assert f"(commit {commit}) from {olah['url']}" in out.stdout
    assert f"{N_EPISODES} episodes, {N_EPISODES * N_FRAMES} frames" in out.stdout
    assert f"hub pull: dataset {DATASET_REPO}@v3.0 from {olah['url']}: commit {commit}" in out.stderr
    assert tree_bytes(tmp_path / "cli") == tree_bytes(olah["dataset"])
    assert tripwire.requests[before:] == []


def test_olah_is_read_only_and_push_says_so(hub_client, olah, no_outside_requests, tiny_dataset):
    with pytest.raises(WorkerError) as err:
        hub_client.push(
            path=str(tiny_dataset), repo_id=DATASET_REPO, repo_type="dataset", endpoint=olah["url"]
        )
    assert "40" in str(err.value)  # olah answers writes with 404/405
