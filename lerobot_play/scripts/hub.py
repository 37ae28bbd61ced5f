"""``lerobot-play hub push|pull --key=value ...``: move datasets and checkpoints to and from a Hub.

Examples::

    lerobot-play hub push --path=outputs/play_human --repo_id=me/playroom-human --repo_type=dataset
    lerobot-play hub push --path=outputs/train/bc/checkpoints/last --repo_id=me/play-bc --repo_type=model \
        --revision=exp1 --tag=v0.1 --endpoint=http://mirror.local:8090
    lerobot-play hub pull --repo_id=me/playroom-human --repo_type=dataset --revision=v3.0 --local_dir=data/ph

Flags are documented in :mod:`lerobot_play.hub.configs`; behaviour in ``docs/hub.md``.
"""

from __future__ import annotations

import logging
import sys

import draccus
from huggingface_hub.errors import HfHubHTTPError

try:  # huggingface_hub 2 talks HTTP through httpx2, 1.x through httpx
    import httpx2 as httpx
except ModuleNotFoundError:  # pragma: no cover - huggingface_hub 1.x
    import httpx  # type: ignore[no-redef]  # the same API under its 1.x name

from lerobot_play.hub.configs import HubPullConfig, HubPushConfig
from lerobot_play.hub.endpoint import HubInputError
from lerobot_play.hub.push import HubPushError

_USAGE = (
    "usage: lerobot-play hub push --path=DIR --repo_id=NS/NAME --repo_type=dataset|model [--revision=BRANCH] "
    "[--tag=TAG] [--endpoint=URL] [--private=false] [--card=true] [--dry_run=false]\n"
    "       lerobot-play hub pull --repo_id=NS/NAME --repo_type=dataset|model [--revision=REV_OR_TAG] "
    "[--local_dir=DIR] [--endpoint=URL]\n"
    "`lerobot-play hub push --help` / `lerobot-play hub pull --help` list every flag."
)


def _log_to_stderr() -> None:
    """Show the INFO lines of :mod:`lerobot_play.hub` (endpoint, repo, revision, files, bytes, commit)."""
    logger = logging.getLogger("lerobot_play.hub")
    if not logger.handlers:
        handler = logging.StreamHandler()
        handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
        logger.addHandler(handler)
        logger.setLevel(logging.INFO)
        logger.propagate = False


def main(argv: list[str]) -> None:
    """Run ``hub push`` or ``hub pull`` with LeRobot-style flags."""
    if not argv or argv[0] in ("-h", "--help"):
        print(_USAGE)
        return
    action, rest = argv[0], argv[1:]
    if action not in ("push", "pull"):
        sys.exit(f"lerobot-play hub: action={action!r}: expected 'push' or 'pull'\n\n{_USAGE}")
    _log_to_stderr()
    try:
        if action == "push":
            from lerobot_play.hub.push import push

            cfg = draccus.parse(config_class=HubPushConfig, args=rest)
            result = push(
                cfg.path, cfg.repo_id, cfg.repo_type, revision=cfg.revision, tag=cfg.tag, endpoint=cfg.endpoint,
                private=cfg.private, card=cfg.card, license=cfg.license, push_videos=cfg.push_videos,
                commit_message=cfg.commit_message, dry_run=cfg.dry_run,
            )  # fmt: skip
            if result.dry_run:
                print("\n".join(result.files))
                print(
                    f"dry run: {result.num_files} files, {result.num_bytes} bytes would be pushed to "
                    f"{result.repo_type} {result.repo_id}@{result.revision} on {result.endpoint}; nothing was sent"
                )
                return
            print(
                f"pushed {result.repo_type} {result.repo_id}@{result.revision} to {result.endpoint}: "
                f"commit {result.commit_oid} ({'new' if result.new_commit else 'unchanged'}), "
                f"{result.num_files} files, {result.num_bytes} bytes, tags {list(result.tags)}"
            )
        else:
            from lerobot_play.hub.pull import pull

            pull_cfg = draccus.parse(config_class=HubPullConfig, args=rest)
            pulled = pull(
                pull_cfg.repo_id, pull_cfg.repo_type, pull_cfg.revision, pull_cfg.local_dir, pull_cfg.endpoint
            )
            print(
                f"pulled {pulled.repo_type} {pulled.repo_id}@{pulled.revision} (commit {pulled.commit_oid}) "
                f"from {pulled.endpoint}: {pulled.num_files} files, {pulled.num_bytes} bytes -> {pulled.local_dir}"
                f"\n{pulled.description}"
            )
    except HubInputError as err:
        sys.exit(f"lerobot-play hub {action}: {err}")
    except draccus.utils.ParsingError as err:
        if isinstance(err.__cause__, HubInputError):  # raised by the config's __post_init__
            sys.exit(f"lerobot-play hub {action}: {err.__cause__}")
        raise
    except (HubPushError, httpx.HTTPError, HfHubHTTPError) as err:
        # network and server errors: one clear line, not a traceback (the remote is unchanged, see docs/hub.md)
        sys.exit(f"lerobot-play hub {action} failed: {type(err).__name__}: {err}")
