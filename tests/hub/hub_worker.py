"""Client side of the hub tests, run in ONE spawned worker process with its own environment.

The test session runs with ``HF_HUB_OFFLINE=1`` (``tests/conftest.py``), and ``huggingface_hub`` reads it
when imported, blocking every request. So the real client runs here: :func:`init` sets the environment
(``HF_HUB_OFFLINE=0``, a token, a tripwire proxy for every non-loopback host) *before* anything imports
``huggingface_hub``. Nothing in the client is patched. Results and errors come back as plain picklable
values.
"""

from __future__ import annotations

import functools
import os
import traceback


class WorkerError(RuntimeError):
    """An exception raised in the worker, flattened to its type name and message (HTTP errors don't pickle)."""


def init(env: dict[str, str]) -> None:
    """Pool initializer: set the client's environment before huggingface_hub is imported."""
    os.environ.update(env)
    import huggingface_hub.constants as constants

    assert not constants.HF_HUB_OFFLINE, "the worker must run with HF_HUB_OFFLINE=0"


def _flat(fn):
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except Exception as err:  # noqa: BLE001 - re-raised as a picklable error
            raise WorkerError(f"{type(err).__name__}: {err}\n{traceback.format_exc(limit=3)}") from None

    return wrapper


@_flat
def push(**kwargs):
    """``lerobot_play.hub.push(**kwargs)``; with ``env_endpoint``, the endpoint comes from ``HF_ENDPOINT``."""
    from lerobot_play.hub import push as hub_push

    env_endpoint = kwargs.pop("env_endpoint", None)
    if env_endpoint is None:
        return hub_push(**kwargs)
    previous = os.environ.get("HF_ENDPOINT")
    os.environ["HF_ENDPOINT"] = env_endpoint
    try:
        return hub_push(**kwargs)
    finally:
        os.environ.pop("HF_ENDPOINT") if previous is None else os.environ.__setitem__("HF_ENDPOINT", previous)


@_flat
def pull(**kwargs):
    """``lerobot_play.hub.pull(**kwargs)``."""
    from lerobot_play.hub import pull as hub_pull

    return hub_pull(**kwargs)


@_flat
def snapshot(endpoint: str, repo_id: str, repo_type: str, revision: str, local_dir: str) -> str:
    """Read a repo back with the plain client (``snapshot_download``), independent of lerobot_play."""
    from huggingface_hub import snapshot_download

    return snapshot_download(
        repo_id, repo_type=repo_type, revision=revision, local_dir=local_dir, endpoint=endpoint
    )


@_flat
def refs(endpoint: str, repo_id: str, repo_type: str) -> dict[str, dict[str, str]]:
    """Branches and tags of a repo, ``{"branches": {name: oid}, "tags": {name: oid}}``."""
    from huggingface_hub import HfApi

    out = HfApi(endpoint=endpoint).list_repo_refs(repo_id, repo_type=repo_type)
    return {
        "branches": {b.name: b.target_commit for b in out.branches},
        "tags": {t.name: t.target_commit for t in out.tags},
    }


@_flat
def stock_card_validate(content: str) -> str:
    """Call stock ``RepoCard.validate()`` (the trap): returns the error it raises."""
    from huggingface_hub import RepoCard

    try:
        RepoCard(content).validate(repo_type="dataset")
    except Exception as err:  # noqa: BLE001 - the error is the result
        return f"{type(err).__name__}: {err}"
    return "validated"


@_flat
def xet_state() -> dict[str, bool]:
    """Whether Xet is switched off in this process, and whether hf_xet is installed."""
    import importlib.util

    from huggingface_hub import constants

    return {
        "HF_HUB_DISABLE_XET": constants.HF_HUB_DISABLE_XET,
        "hf_xet_installed": importlib.util.find_spec("hf_xet") is not None,
    }


def warm_up() -> None:
    """Import what the client calls need, while the test process builds its fixtures (2 cores)."""
    import lerobot.datasets.utils  # noqa: F401 - the dataset card

    import lerobot_play.hub  # noqa: F401


@_flat
def cli(argv: list[str]) -> str:
    """Run ``lerobot-play <argv>`` in the worker; returns what it printed on stdout."""
    import contextlib
    import io

    from lerobot_play.cli import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        main(argv)
    return out.getvalue()
