"""Training precision that the machine can run: bf16/fp16 autocast falls back to float32 where unsupported.

``lerobot-train`` turns ``policy.dtype`` into Accelerate's mixed precision. On a CPU, oneDNN runs a bf16
LSTM/GRU only with AVX-512 (BF16/AMX) support; on an AVX2-only CPU the first training step fails with
"could not create a primitive descriptor for the LSTM forward propagation primitive". LeRobot deactivates
``use_amp`` where AMP is unavailable (``PreTrainedConfig.__post_init__``); this does the same for
``dtype``: a one-off probe runs a tiny recurrent layer under autocast, and a config whose precision fails
it is switched to ``"float32"`` with a warning (the resolved config, saved with the checkpoint, says so).
"""

from __future__ import annotations

import functools
import logging

import torch

logger = logging.getLogger(__name__)

_TORCH_DTYPES = {"bfloat16": torch.bfloat16, "float16": torch.float16}


@functools.cache
def autocast_supported(device_type: str, dtype: str) -> bool:
    """Whether an LSTM and a GRU run forward and backward under ``dtype`` autocast on ``device_type``."""
    if dtype == "float32":
        return True
    try:
        x = torch.zeros(2, 3, 4, device=device_type, requires_grad=True)
        with torch.autocast(device_type=device_type, dtype=_TORCH_DTYPES[dtype]):
            outputs = [rnn.to(device_type)(x)[0] for rnn in (torch.nn.LSTM(4, 8), torch.nn.GRU(4, 8))]
        torch.stack(outputs).float().sum().backward()
    except (RuntimeError, TypeError, ValueError) as err:
        logger.debug("%s autocast probe on %s failed: %s", dtype, device_type, err)
        return False
    return True


def resolve_dtype(config_name: str, dtype: str, device: str | None) -> str:
    """``dtype`` if the device runs it, else ``"float32"`` (with a warning naming the config field)."""
    device_type = torch.device(device).type if device else "cpu"
    if autocast_supported(device_type, dtype):
        return dtype
    logger.warning(
        "%s.dtype=%r is not supported on this %s (a probe LSTM/GRU step under %s autocast failed, e.g. a CPU "
        "without AVX-512 BF16/AMX); training in float32 instead.",
        config_name,
        dtype,
        device_type,
        dtype,
    )
    return "float32"
