"""Pull a dataset or policy checkpoint from the Hub or a Hub mirror with ``snapshot_download``.

The revision (branch, tag or commit) is resolved to a commit id first and the snapshot is downloaded at that
commit, so the files are one consistent tree even if the branch moves meanwhile. A pulled dataset loads with
stock ``LeRobotDataset(repo_id, root=local_dir)``; a pulled checkpoint with stock
``PreTrainedConfig.from_pretrained(local_dir)`` / ``<Policy>.from_pretrained(local_dir)``.
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from pathlib import Path

from lerobot_play.hub.endpoint import require_online, resolve_endpoint, xet_policy
from lerobot_play.hub.folders import (
    HIDDEN_PREFIXES,
    describe_pulled,
    validate_ref_name,
    validate_repo_id,
    validate_repo_type,
)

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class PullResult:
    """What a pull did.

    Attributes:
        endpoint: the Hub base URL used.
        repo_id: ``namespace/name``.
        repo_type: ``"dataset"`` or ``"model"``.
        revision: the revision asked for (``main`` by default).
        commit_oid: the commit it resolved to, and that was downloaded.
        local_dir: where the files are.
        num_files: files in the snapshot (``.cache/`` bookkeeping excluded).
        num_bytes: their total size.
        description: what the folder holds (episodes/frames, or policy type).
    """

    endpoint: str
    repo_id: str
    repo_type: str
    revision: str
    commit_oid: str
    local_dir: Path
    num_files: int
    num_bytes: int
    description: str


def default_cache_dir(repo_type: str) -> Path | None:
    """Where a pull without ``local_dir`` goes: LeRobot's dataset hub cache, or the default HF cache."""
    if repo_type != "dataset":
        return None
    home = (
        os.environ.get("HF_LEROBOT_HOME")
        or Path(os.environ.get("HF_HOME", "~/.cache/huggingface")) / "lerobot"
    )
    return Path(home).expanduser() / "hub"


def pull(
    repo_id: str,
    repo_type: str,
    revision: str | None = None,
    local_dir: str | Path | None = None,
    endpoint: str | None = None,
    token: str | None = None,
) -> PullResult:
    """Download ``repo_id`` at ``revision`` into ``local_dir``.

    Args:
        repo_id: ``namespace/name``.
        repo_type: ``"dataset"`` or ``"model"``.
        revision: branch, tag or commit id; ``None`` means ``main``.
        local_dir: plain folder to download into. ``None``: the revision-safe snapshot cache (for datasets
            ``$HF_LEROBOT_HOME/hub``, as stock LeRobot uses; for models the default HF cache).
        endpoint: Hub base URL; ``None`` reads ``HF_ENDPOINT`` now, else the public Hub.
        token: Hub token; ``None`` uses ``HF_TOKEN`` / the stored login.

    Returns:
        A :class:`PullResult`.
    """
    from huggingface_hub import HfApi, snapshot_download

    validate_repo_id(repo_id)
    validate_repo_type(repo_type)
    revision = validate_ref_name("revision", revision) or "main"
    endpoint = resolve_endpoint(endpoint)
    require_online()

    with xet_policy(endpoint):
        api = HfApi(endpoint=endpoint, token=token)
        commit = api.repo_info(repo_id, repo_type=repo_type, revision=revision).sha
        if commit is None:
            raise RuntimeError(f"hub pull: {endpoint} named no commit for {repo_type} {repo_id}@{revision}")
        logger.info("hub pull: %s %s@%s from %s: commit %s", repo_type, repo_id, revision, endpoint, commit)
        target = (
            {"local_dir": str(local_dir)}
            if local_dir is not None
            else {"cache_dir": default_cache_dir(repo_type)}
        )
        path = Path(
            snapshot_download(
                repo_id, repo_type=repo_type, revision=commit, endpoint=endpoint, token=token, **target
            )
        )
    description = describe_pulled(path, repo_type)
    files = [
        p
        for p in path.rglob("*")
        if p.is_file() and not p.relative_to(path).as_posix().startswith(HIDDEN_PREFIXES)
    ]
    num_bytes = sum(p.stat().st_size for p in files)
    logger.info("hub pull: %d files, %d bytes in %s: %s", len(files), num_bytes, path, description)
    return PullResult(
        endpoint=endpoint,
        repo_id=repo_id,
        repo_type=repo_type,
        revision=revision,
        commit_oid=commit,
        local_dir=path,
        num_files=len(files),
        num_bytes=num_bytes,
        description=description,
    )
