"""Push to the loopback Hub-API server with the real huggingface_hub client, then read back and compare."""

from __future__ import annotations

from pathlib import Path

from hub_testlib import DATASET_REPO, N_EPISODES, N_FRAMES, tree_bytes

REMOTE_ONLY = (".gitattributes", "README.md")


def _read_back(hub_client, fake_hub, repo_id, repo_type, revision, dest: Path) -> dict[str, bytes]:
    hub_client.snapshot(endpoint=fake_hub.url, repo_id=repo_id, repo_type=repo_type, revision=revision,
                        local_dir=str(dest))  # fmt: skip
    return tree_bytes(dest)


def test_push_dataset_with_hf_endpoint_then_read_back(hub_client, fake_hub, tiny_dataset, tmp_path):
    result = hub_client.push(path=str(tiny_dataset), repo_id=DATASET_REPO, repo_type="dataset",
                             env_endpoint=fake_hub.url)  # fmt: skip
    assert result.endpoint == fake_hub.url and result.revision == "main" and result.new_commit
    assert result.tags == ("v3.0",)
    local = tree_bytes(tiny_dataset)
    assert result.num_files == len(local) + 1  # + README.md card

    remote = _read_back(hub_client, fake_hub, DATASET_REPO, "dataset", "v3.0", tmp_path / "back")
    assert {k: v for k, v in remote.items() if k not in REMOTE_ONLY} == local
    card = remote["README.md"].decode()
    assert card.startswith("---\n") and "LeRobot" in card and "robotics" in card

    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    ds = LeRobotDataset(DATASET_REPO, root=tmp_path / "back")
    assert ds.num_episodes == N_EPISODES and len(ds) == N_EPISODES * N_FRAMES

    # the card went to the configured endpoint's validate-yaml, never elsewhere
    assert fake_hub.count(lambda m, h, p: p == "/api/validate-yaml") >= 1

    again = hub_client.push(
        path=str(tiny_dataset), repo_id=DATASET_REPO, repo_type="dataset", endpoint=fake_hub.url
    )
    assert not again.new_commit and again.commit_oid == result.commit_oid
