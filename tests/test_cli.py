"""The `lerobot-play` dispatcher."""

import subprocess
import sys

import pytest

from lerobot_play import cli


def test_help_lists_every_command(capsys):
    cli.main(["--help"])
    out = capsys.readouterr().out
    for name in cli.COMMANDS:
        assert name in out


def test_unknown_command_names_the_valid_ones():
    with pytest.raises(SystemExit) as exc:
        cli.main(["no_such_command"])
    assert "no_such_command" in str(exc.value) and "demo" in str(exc.value)


def test_console_script_is_installed():
    out = subprocess.run(
        [sys.executable, "-m", "lerobot_play.cli", "--help"], capture_output=True, text=True, check=True
    )
    assert "usage: lerobot-play" in out.stdout
