"""Training precision falls back to float32 where the CPU cannot run bf16 recurrent layers."""

from __future__ import annotations

import logging

import pytest
import torch

from lerobot_play.policies.common import precision
from lerobot_play.policies.gcbc.configuration_gcbc import GCBCConfig
from lerobot_play.policies.lmp.configuration_lmp import LMPConfig
from lerobot_play.policies.play_bc.configuration_play_bc import PlayBCConfig

CONFIGS = (PlayBCConfig, LMPConfig, GCBCConfig)


@pytest.mark.parametrize("config_cls", CONFIGS)
def test_unsupported_bf16_falls_back_to_float32_with_a_warning(config_cls, monkeypatch, caplog):
    monkeypatch.setattr(precision, "autocast_supported", lambda device_type, dtype: dtype == "float32")
    with caplog.at_level(logging.WARNING, logger=precision.__name__):
        config = config_cls(dtype="bfloat16", device="cpu")
    assert config.dtype == "float32"
    assert f"{config_cls.__name__}.dtype='bfloat16'" in caplog.text


@pytest.mark.parametrize("config_cls", CONFIGS)
def test_supported_bf16_is_kept(config_cls, monkeypatch):
    monkeypatch.setattr(precision, "autocast_supported", lambda device_type, dtype: True)
    assert config_cls(dtype="bfloat16", device="cpu").dtype == "bfloat16"


def test_probe_agrees_with_a_real_bf16_lstm_step():
    """Where the probe says bf16 works, a real LSTM step runs; where it says no, the step raises."""
    lstm = torch.nn.LSTM(19, 32, num_layers=2, batch_first=True)
    x = torch.randn(4, 16, 19)

    def step() -> None:
        with torch.autocast(device_type="cpu", dtype=torch.bfloat16):
            out, _ = lstm(x)
        out.float().square().mean().backward()

    if precision.autocast_supported("cpu", "bfloat16"):
        step()
    else:
        with pytest.raises(RuntimeError):
            step()


def test_float32_needs_no_probe():
    assert precision.autocast_supported("cpu", "float32")
    assert precision.resolve_dtype("PlayBCConfig", "float32", None) == "float32"
