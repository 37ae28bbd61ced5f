"""Shared constants and helpers of the hub tests (the fixtures are in ``conftest.py``)."""

from __future__ import annotations

import glob
import os
import shutil
import socket
import subprocess
import sys
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
OLAH_VERSION = "0.5.4"
OLAH_VENV = REPO_ROOT / ".venv-olah"
OLAH_STAMP = OLAH_VENV / f".olah-{OLAH_VERSION}-installed"
DATASET_REPO = "playtest/tiny-play"
MODEL_REPO = "playtest/tiny-act"
N_EPISODES, N_FRAMES = 2, 12
CLIENT_TIMEOUT_S = 180


def tree_bytes(folder: Path, skip: tuple[str, ...] = ()) -> dict[str, bytes]:
    """``{relative path: bytes}`` of every file under ``folder``, minus ``.cache/`` and ``skip`` paths."""
    out = {}
    for path in sorted(p for p in Path(folder).rglob("*") if p.is_file()):
        rel = path.relative_to(folder).as_posix()
        if not rel.startswith(".cache/") and rel not in skip:
            out[rel] = path.read_bytes()
    return out


def client_env(tripwire_url: str) -> dict[str, str]:
    """Environment of every client process: online, a token, all non-loopback traffic to the tripwire."""
    return {
        "HF_HUB_OFFLINE": "0",
        "HF_HUB_DISABLE_XET": "0",  # so that it is lerobot_play that turns Xet off for mirrors
        "HF_TOKEN": "hf_loopback_test_token",
        "HTTP_PROXY": tripwire_url,
        "HTTPS_PROXY": tripwire_url,
        "ALL_PROXY": tripwire_url,
        "NO_PROXY": "127.0.0.1,localhost",
    }


def _find_python() -> str:
    """python3.12 on PATH or a pyenv 3.12 (as the Makefile), else any Python >= 3.10 that runs."""
    candidates = [
        "python3.12",
        *sorted(glob.glob(os.path.expanduser("~/.pyenv/versions/3.12*/bin/python3.12"))),
    ]
    candidates += ["python3.13", "python3.11", "python3.10", sys.executable]
    for candidate in candidates:
        exe = shutil.which(candidate) or (candidate if os.path.isfile(candidate) else None)
        if exe is None:
            continue
        check = [exe, "-c", "import sys, venv; assert sys.version_info >= (3, 10)"]
        if subprocess.run(check, capture_output=True).returncode == 0:
            return exe
    raise RuntimeError("no Python >= 3.10 found to create olah's virtualenv (tried python3.12, pyenv 3.12*)")


def ensure_olah() -> Path:
    """``olah-cli`` from ``<repo>/.venv-olah``, creating the virtualenv from nothing if needed.

    Fast path (about 20 s): a venv without its own pip, filled by this interpreter's pip
    (``pip --python``) with no bytecode compilation. Fallback: a plain venv and its own pip.
    """
    cli = OLAH_VENV / "bin" / "olah-cli"
    if OLAH_STAMP.is_file() and cli.is_file():
        return cli
    python = _find_python()
    flags = ["install", "-q", "--disable-pip-version-check", "--no-compile", f"olah=={OLAH_VERSION}"]
    shutil.rmtree(OLAH_VENV, ignore_errors=True)
    subprocess.run([python, "-m", "venv", "--without-pip", str(OLAH_VENV)], check=True)
    venv_python = str(OLAH_VENV / "bin" / "python")
    fast = subprocess.run([sys.executable, "-m", "pip", "--python", venv_python, *flags], timeout=900)
    if fast.returncode != 0:
        shutil.rmtree(OLAH_VENV, ignore_errors=True)
        subprocess.run([python, "-m", "venv", str(OLAH_VENV)], check=True)
        subprocess.run([venv_python, "-m", "pip", *flags], check=True, timeout=900)
    OLAH_STAMP.write_text(f"olah=={OLAH_VERSION}\n")
    return cli


def _git(repo: Path, *args: str) -> str:
    cmd = ["git", "-C", str(repo), "-c", "user.name=test", "-c", "user.email=test@example.invalid", *args]
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip()


def make_git_mirror(src: Path, dest: Path, tag: str) -> dict[str, str]:
    """A plain git repo of ``src`` (tagged ``tag``), then one more commit on main; returns the commit ids."""
    shutil.copytree(src, dest, ignore=shutil.ignore_patterns(".cache"))
    dest.mkdir(parents=True, exist_ok=True)
    _git(dest, "init", "-q", "-b", "main")
    _git(dest, "add", "-A")
    _git(dest, "commit", "-q", "-m", "tiny repo")
    _git(dest, "tag", tag)
    tagged = _git(dest, "rev-parse", "HEAD")
    (dest / "NOTES.md").write_text("added on main after the tag\n")
    _git(dest, "add", "NOTES.md")
    _git(dest, "commit", "-q", "-m", "notes")
    return {tag: tagged, "main": _git(dest, "rev-parse", "HEAD")}


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]
