"""`--numerics=portable`: the flag, the re-exec into the portable environment, and the fingerprint."""

import json
import os
import platform
import subprocess
import sys

import pytest

from lerobot_play import numerics


def _child_env(**extra) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in numerics.PORTABLE_ENV}
    return {**env, **extra}


def _fingerprint_of(*flags: str) -> dict:
    out = subprocess.run(
        [sys.executable, "-m", "lerobot_play.cli", *flags, "numerics"],
        capture_output=True,
        text=True,
        check=True,
        env=_child_env(),
    ).stdout
    return json.loads(out[out.index("{") : out.rindex("}") + 1])


def test_flag_is_taken_from_anywhere_and_defaults_to_native():
    assert numerics.split_numerics_flag(["record", "--seed=1"]) == ("native", ["record", "--seed=1"])
    assert numerics.split_numerics_flag(["--numerics=portable", "record", "--seed=1"]) == (
        "portable",
        ["record", "--seed=1"],
    )
    assert numerics.split_numerics_flag(["record", "--numerics=native"]) == ("native", ["record"])


def test_bad_value_names_the_flag_the_value_and_the_choices():
    with pytest.raises(ValueError, match=r"--numerics='fast': expected one of \('native', 'portable'\)"):
        numerics.split_numerics_flag(["record", "--numerics=fast"])
    with pytest.raises(SystemExit, match="--numerics='fast'"):
        from lerobot_play import cli

        cli.main(["record", "--numerics=fast"])


def test_reexec_only_when_portable_is_asked_for_and_not_yet_in_effect(monkeypatch):
    for key in numerics.PORTABLE_ENV:
        monkeypatch.delenv(key, raising=False)
    assert numerics.reexec_argv("native", ["record"]) is None
    argv, env = numerics.reexec_argv("portable", ["record", "--seed=3"])
    assert argv == [sys.executable, "-m", "lerobot_play.cli", "record", "--seed=3"]
    assert all(env[k] == v for k, v in numerics.PORTABLE_ENV.items())
    for key, value in numerics.PORTABLE_ENV.items():
        monkeypatch.setenv(key, value)
    assert numerics.portable_env_active()
    monkeypatch.setenv(
        "NPY_DISABLE_CPU_FEATURES", numerics.PORTABLE_ENV["NPY_DISABLE_CPU_FEATURES"].replace(" ", ",")
    )
    assert numerics.portable_env_active()  # numpy's comma-separated spelling counts too
    monkeypatch.setenv("NPY_DISABLE_CPU_FEATURES", "AVX512F")
    assert not numerics.portable_env_active()
    for key, value in numerics.PORTABLE_ENV.items():
        monkeypatch.setenv(key, value)
    assert numerics.reexec_argv("portable", ["record"]) is None  # the re-executed process does not loop


def test_portable_run_uses_no_avx512_kernels_and_says_so():
    native, portable = _fingerprint_of(), _fingerprint_of("--numerics=portable")
    assert native["portable"] is False and portable["portable"] is True
    assert not any(name.startswith("AVX512") for name in portable["numpy_simd"])
    if platform.machine() == "x86_64" and portable["openblas_core"] is not None:
        assert portable["openblas_core"] == "Haswell"
    assert set(portable["numpy_simd"]) <= set(native["numpy_simd"])


def test_record_reports_its_numerics(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "lerobot_play.cli", "record", "--numerics=portable"]
        + [f"--output_dir={tmp_path / 'play'}", "--minutes=0.05", "--episode_seconds=3", "--seed=0"],
        capture_output=True,
        text=True,
        check=True,
        env=_child_env(),
    ).stdout
    assert "(portable numerics)" in out
    assert (tmp_path / "play" / "meta" / "info.json").is_file()
