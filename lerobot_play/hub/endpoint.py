"""Which Hub a transfer talks to, and the per-endpoint switches that come with it (offline mode, Xet).

``huggingface_hub`` reads ``HF_ENDPOINT`` once, when it is imported. This module reads it again at call time,
and every call in :mod:`lerobot_play.hub` passes the result explicitly as ``endpoint=``, so
``--endpoint=URL`` and a late ``HF_ENDPOINT`` both take effect. Stock LeRobot code (for example
``LeRobotDataset(repo_id)`` with no ``root``) still uses the import-time value: export ``HF_ENDPOINT`` before
starting Python for those.
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Iterator
from urllib.parse import urlsplit

logger = logging.getLogger(__name__)

PUBLIC_ENDPOINT = "https://huggingface.co"
"""The public Hugging Face Hub, used when neither ``--endpoint`` nor ``HF_ENDPOINT`` is set."""

PUBLIC_HOSTS = ("huggingface.co", "hf.co")
"""Host names of the public Hub: the only endpoints where Xet storage is left on."""


class HubInputError(ValueError):
    """A bad argument to a Hub command: the message names the field, the value and what was expected."""


def resolve_endpoint(endpoint: str | None) -> str:
    """The Hub base URL to use: ``endpoint`` if given, else ``$HF_ENDPOINT``, else the public Hub.

    Args:
        endpoint: an ``http(s)://host[:port]`` URL, or ``None``.

    Returns:
        The URL without a trailing slash.

    Raises:
        HubInputError: if the URL is not ``http://`` or ``https://`` with a host.
    """
    field, value = ("endpoint", endpoint) if endpoint else ("HF_ENDPOINT", os.environ.get("HF_ENDPOINT"))
    if not value:
        return PUBLIC_ENDPOINT
    parts = urlsplit(value)
    if parts.scheme not in ("http", "https") or not parts.hostname:
        raise HubInputError(f"{field}={value!r}: expected an http:// or https:// URL with a host")
    if parts.query or parts.fragment:
        raise HubInputError(f"{field}={value!r}: expected a base URL without '?query' or '#fragment'")
    return value.rstrip("/")


def is_public_endpoint(endpoint: str) -> bool:
    """Whether ``endpoint`` is the public Hugging Face Hub (and not a mirror or a private Hub)."""
    return (urlsplit(endpoint).hostname or "").lower() in PUBLIC_HOSTS


def require_online() -> None:
    """Fail early, with the fix, when ``huggingface_hub`` was imported in offline mode.

    ``huggingface_hub`` blocks every HTTP request when ``HF_HUB_OFFLINE=1`` was set at import time; that
    would otherwise surface as an ``OfflineModeIsEnabled`` error from deep inside a transfer.

    Raises:
        HubInputError: if offline mode is on.
    """
    from huggingface_hub import constants

    if constants.is_offline_mode():
        raise HubInputError(
            "HF_HUB_OFFLINE=1 (read when huggingface_hub was imported): expected it unset or 0 to push or "
            "pull; run the command again with HF_HUB_OFFLINE=0"
        )


@contextlib.contextmanager
def xet_policy(endpoint: str) -> Iterator[bool]:
    """Turn Xet storage off for the duration of a transfer when ``endpoint`` is not the public Hub.

    With ``hf_xet`` installed, ``huggingface_hub`` 1.x uploads and downloads through Xet with no LFS
    fallback, and a mirror has no Xet service. ``huggingface_hub`` decides per call, through
    ``utils._runtime.is_xet_available()`` which reads ``constants.HF_HUB_DISABLE_XET``: this sets that
    constant (the same switch as ``HF_HUB_DISABLE_XET=1``) and restores it afterwards.

    Args:
        endpoint: the resolved endpoint of the transfer.

    Yields:
        ``True`` when Xet is off for this transfer.
    """
    from huggingface_hub import constants

    previous = constants.HF_HUB_DISABLE_XET
    disable = previous or not is_public_endpoint(endpoint)
    if disable and not previous:
        logger.info(
            "hub: endpoint %s is not the public Hub: Xet storage off for this transfer (LFS)", endpoint
        )
    constants.HF_HUB_DISABLE_XET = disable
    try:
        yield disable
    finally:
        constants.HF_HUB_DISABLE_XET = previous
