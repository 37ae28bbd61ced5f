"""``--key=value`` flags of a ``lerobot-play`` command, with bad flags reported as one line."""

from __future__ import annotations

import contextlib
import io
import sys

import draccus
from draccus.utils import DecodingError, ParsingError

ARGPARSE_ERROR = ": error: "


def parse_flags[C](command: str, config_class: type[C], argv: list[str]) -> C:
    """``config_class`` parsed from ``argv``; ``--help`` prints the flags and exits 0.

    Exits with the single line ``lerobot-play <command>: <message>`` (exit code 1, or argparse's 2 for an
    unknown or malformed flag) naming the flag, the value and what was expected; the command has written
    nothing at that point.
    """
    usage = io.StringIO()
    try:
        with contextlib.redirect_stderr(usage):  # argparse prints its usage block there before exiting
            return draccus.parse(config_class=config_class, args=argv)
    except ParsingError as err:
        sys.exit(f"lerobot-play {command}: {flag_error(err)}")
    except SystemExit as stop:
        if not stop.code:
            sys.stderr.write(usage.getvalue())
            raise
        last = (usage.getvalue().strip().splitlines() or [""])[-1]
        message = last.split(ARGPARSE_ERROR, 1)[-1]
        print(
            f"lerobot-play {command}: {message}; `lerobot-play {command} --help` lists the flags",
            file=sys.stderr,
        )
        raise


def flag_error(err: ParsingError) -> str:
    """The message of a failed parse: a config check's own ``ValueError``, else draccus's (which names the flag)."""
    if not isinstance(err, DecodingError) and isinstance(err.__cause__, ValueError):
        return " ".join(str(err.__cause__).split())
    return " ".join(str(err).split())
