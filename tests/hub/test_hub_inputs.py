"""Bad input is refused before any network call, with the field, the value and what was expected."""

from __future__ import annotations

import json
import shutil

import pytest
from hub_testlib import DATASET_REPO

from lerobot_play.hub import HubInputError, is_public_endpoint, pull, push, resolve_endpoint
from lerobot_play.hub.endpoint import PUBLIC_ENDPOINT, require_online, xet_policy
from lerobot_play.hub.folders import list_files, resolve_folder
from lerobot_play.scripts import hub as hub_script


@pytest.mark.parametrize("repo_id", ["noslash", "a/b/c", "/name", "ns/", "ns/bad name", "ns/..x", ""])
def test_bad_repo_id(repo_id, tiny_dataset):
    with pytest.raises(HubInputError, match=r"repo_id=.*expected 'namespace/name'"):
        push(tiny_dataset, repo_id, "dataset", endpoint="http://127.0.0.1:9")


def test_unknown_repo_type(tiny_dataset):
    with pytest.raises(HubInputError, match=r"repo_type='space': expected one of \['dataset', 'model'\]"):
        push(tiny_dataset, DATASET_REPO, "space")
    with pytest.raises(HubInputError, match="repo_type='datasets'"):
        pull(DATASET_REPO, "datasets")


def test_missing_and_wrong_folders(tmp_path, tiny_dataset, tiny_checkpoint):
    with pytest.raises(HubInputError, match=r"path='.*nope': expected an existing directory"):
        push(tmp_path / "nope", DATASET_REPO, "dataset")
    with pytest.raises(HubInputError, match="expected a LeRobotDataset v3 folder"):
        push(tiny_checkpoint, DATASET_REPO, "dataset")
    with pytest.raises(HubInputError, match=r"expected a policy checkpoint .*missing \['config.json'"):
        push(tiny_dataset, "ns/model", "model")
    old = tmp_path / "old"
    shutil.copytree(tiny_dataset, old)
    info = json.loads((old / "meta" / "info.json").read_text())
    (old / "meta" / "info.json").write_text(json.dumps({**info, "codebase_version": "v2.1"}))
    with pytest.raises(HubInputError, match="codebase_version='v2.1', expected v3.x"):
        push(old, DATASET_REPO, "dataset")


def test_bad_refs_and_endpoints(tiny_dataset, monkeypatch):
    with pytest.raises(HubInputError, match="revision='my branch'"):
        push(tiny_dataset, DATASET_REPO, "dataset", revision="my branch")
    with pytest.raises(HubInputError, match="tag='-v1'"):
        push(tiny_dataset, DATASET_REPO, "dataset", tag="-v1")
    with pytest.raises(HubInputError, match="endpoint='ftp://mirror': expected an http:// or https:// URL"):
        pull(DATASET_REPO, "dataset", endpoint="ftp://mirror")
    monkeypatch.setenv("HF_ENDPOINT", "mirror.local:8090")
    with pytest.raises(HubInputError, match="HF_ENDPOINT='mirror.local:8090'"):
        pull(DATASET_REPO, "dataset")


def test_offline_mode_is_refused_with_the_fix(tiny_dataset):
    """This test process runs with HF_HUB_OFFLINE=1 (tests/conftest.py): push and pull say what to do."""
    with pytest.raises(
        HubInputError, match="HF_HUB_OFFLINE=1 .* run the command again with HF_HUB_OFFLINE=0"
    ):
        require_online()
    with pytest.raises(HubInputError, match="HF_HUB_OFFLINE=1"):
        push(tiny_dataset, DATASET_REPO, "dataset", endpoint="http://127.0.0.1:9")


def test_endpoint_precedence_and_public_detection(monkeypatch):
    monkeypatch.setenv("HF_ENDPOINT", "http://mirror.local:8090/")
    assert resolve_endpoint(None) == "http://mirror.local:8090"
    assert resolve_endpoint("https://hub.example.org") == "https://hub.example.org"
    monkeypatch.delenv("HF_ENDPOINT")
    assert resolve_endpoint(None) == PUBLIC_ENDPOINT
    assert is_public_endpoint("https://huggingface.co") and not is_public_endpoint("http://127.0.0.1:8090")


def test_xet_policy_switches_off_only_for_mirrors_and_restores(monkeypatch):
    from huggingface_hub import constants
    from huggingface_hub.utils._runtime import is_xet_available

    monkeypatch.setattr(constants, "HF_HUB_DISABLE_XET", False)  # as in a user's shell with hf_xet installed
    with xet_policy("http://127.0.0.1:8090") as off:
        assert off and not is_xet_available()
    assert constants.HF_HUB_DISABLE_XET is False
    with xet_policy(PUBLIC_ENDPOINT) as off:
        assert not off and constants.HF_HUB_DISABLE_XET is False


def test_what_is_uploaded(tiny_dataset, tiny_checkpoint, tmp_path):
    ds = tmp_path / "ds"
    shutil.copytree(tiny_dataset, ds)
    (ds / "images" / "cam").mkdir(parents=True)
    (ds / "images" / "cam" / "frame.png").write_bytes(b"png")
    (ds / ".cache" / "huggingface").mkdir(parents=True)
    (ds / ".cache" / "huggingface" / "x.metadata").write_text("x")
    (ds / "README.md").write_text("old card")
    paths = [f.path_in_repo for f in list_files(resolve_folder(ds, "dataset"), "dataset")]
    assert "meta/info.json" in paths and any(p.startswith("data/") for p in paths)
    assert not any(p.startswith(("images/", ".cache/")) or p == "README.md" for p in paths)

    ck = resolve_folder(tiny_checkpoint.parent, "model")  # the checkpoint dir resolves to pretrained_model/
    assert ck == tiny_checkpoint
    names = {f.path_in_repo for f in list_files(ck, "model")}
    assert {"config.json", "model.safetensors", "train_config.json", "policy_preprocessor.json"} <= names


def test_cli_errors_name_the_field(tmp_path, capsys):
    with pytest.raises(SystemExit, match="repo_id='ab': expected 'namespace/name'"):
        hub_script.main(["pull", "--repo_id=ab", "--repo_type=dataset"])
    with pytest.raises(SystemExit, match="path='': expected --path=DIR"):
        hub_script.main(["push", "--repo_id=a/b", "--repo_type=dataset"])
    with pytest.raises(SystemExit, match="action='fetch': expected 'push' or 'pull'"):
        hub_script.main(["fetch"])
    hub_script.main(["--help"])
    assert "lerobot-play hub push --path=DIR" in capsys.readouterr().out
