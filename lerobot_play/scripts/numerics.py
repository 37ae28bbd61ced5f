"""``lerobot-play numerics``: which floating-point kernels this machine uses, and how to make play portable.

Prints the fingerprint of :func:`lerobot_play.numerics.fingerprint` as JSON and the shell line that gives
any command (ours or stock LeRobot's) the portable kernels. ``lerobot-play --numerics=portable numerics``
shows what a portable run uses.
"""

from __future__ import annotations

import json


def main(argv: list[str]) -> None:
    """Print the fingerprint and the portable environment."""
    if argv and argv[0] in ("-h", "--help"):
        print(__doc__)
        return
    if argv:
        raise SystemExit(f"lerobot-play numerics: takes no flags, got {argv}")
    from lerobot_play.numerics import PORTABLE_ENV, describe, fingerprint

    info = fingerprint()
    print(describe(info))
    print(json.dumps(info, indent=2))
    exports = " ".join(f'{key}="{value}"' for key, value in PORTABLE_ENV.items())
    print(f"portable kernels for any command: env {exports} <command>")
