"""Expected running time per stage, from costs measured on the 2-core development box (CPU, no GPU).

The numbers were measured while other jobs kept the load average at 6-10 (see ``docs/pipeline.md``):
a quiet machine is faster. The runner uses them for the plan (``--dry_run=true``) and the first ETA, then
rescales the ETA by the measured/estimated ratio of the stages done so far.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from lerobot_play.pipeline.config import PipelineConfig

CLI_STARTUP_S = 15.0
"""Start of a stock LeRobot CLI process: imports + dataset/policy loading (measured 13-17 s, loaded box)."""
RECORD_FRAMES_PER_S = 600.0
"""Scripted play operator, frames/s (measured 637)."""
CLONE_FRAMES_PER_S = 340.0
"""Cloned play, tiny Play-BC, one worker, 6 envs (measured 341; docs/cloned_play.md for bigger runs)."""
RANDOM_FRAMES_PER_S = 600.0
"""Random exploration, one worker (measured 600)."""
MERGE_S = 3.0
"""In-process merge of a few datasets after the first LeRobot import (measured 1-3 s)."""
EVAL_STEP_S = 0.02
"""One control step of a 2-env eval batch, tiny LMP (measured 0.008-0.029 s wall on the loaded box)."""
TRAIN_STEP_S = {
    # (policy, hidden size) -> s per step at batch 64, one torch thread, bf16, loaded box
    ("play_bc", 64): 0.17,  # measured 0.083 s at batch 32
    ("play_bc", 256): 0.64,  # measured 0.635 s
    ("play_bc", 512): 1.3,
    ("play_bc", 2048): 16.0,
    ("lmp", 64): 0.28,  # measured 0.14 s at batch 32
    ("lmp", 128): 0.47,  # measured 0.471 s
    ("lmp", 256): 0.92,  # docs/lmp.md
    ("lmp", 2048): 32.0,  # docs/lmp.md, paper size
}
"""Measured (or, where marked in docs/pipeline.md, extrapolated) train step costs."""
GPU_TRAIN_STEP_S = {
    # ASSUMED, not measured (no GPU lent to this task): cuDNN LSTM, batch 64 x 64 steps, one data-centre GPU
    ("play_bc", 1024): 0.03,
    ("play_bc", 2048): 0.06,
    ("lmp", 2048): 0.12,
}
"""Assumed GPU train step costs for the ``paper`` config's estimate (see docs/pipeline.md)."""
INPUT_SKIP_FACTOR = 1.4
"""Step cost with ``input_skip_size`` over without: GCBC 2 x 128 + a 256-unit skip, 0.31-0.37 vs 0.23-0.24 s
(two jobs on the 2-core EPYC box, docs/results/decoder_input_skip.md)."""
FRAMES_PER_HOUR = 30 * 3600


def _policy_int(overrides: list[str], key: str, default: int) -> int:
    """The integer ``--policy.<key>=N`` of ``overrides`` (the first such flag), else ``default``."""
    for flag in overrides:
        if flag.startswith(f"--policy.{key}="):
            return int(flag.split("=", 1)[1])
    return default


def _skip_factor(config_path: str, overrides: list[str]) -> float:
    """:data:`INPUT_SKIP_FACTOR` when the train config (or an override) sets ``input_skip_size`` > 0, else 1."""
    try:
        size = int(json.loads(Path(config_path).read_text()).get("policy", {}).get("input_skip_size", 0))
    except (OSError, ValueError):
        size = 0
    return INPUT_SKIP_FACTOR if _policy_int(overrides, "input_skip_size", size) > 0 else 1.0


def train_step_s(policy: str, hidden: int, batch_size: int, device: str = "cpu") -> float:
    """Per-step cost: the measured size nearest ``hidden`` (log scale), scaled by width^2 and batch size."""
    table = TRAIN_STEP_S if device == "cpu" else GPU_TRAIN_STEP_S
    sizes = [h for p, h in table if p == policy]
    nearest = min(sizes, key=lambda h: abs(math.log(h / hidden)))
    return table[(policy, nearest)] * (hidden / nearest) ** 2 * batch_size / 64


def estimate_s(group: str, cfg: PipelineConfig, command: list[str]) -> float:
    """Expected seconds of one stage of ``group`` (see :mod:`lerobot_play.pipeline.stages`)."""
    flags = dict(arg[2:].split("=", 1) for arg in command if arg.startswith("--") and "=" in arg)
    if group == "record":
        return 5.0 + cfg.human.minutes * 60 * 30 / RECORD_FRAMES_PER_S
    if group in ("cloned", "random"):
        rate = CLONE_FRAMES_PER_S if group == "cloned" else RANDOM_FRAMES_PER_S
        return CLI_STARTUP_S + float(flags["hours"]) * FRAMES_PER_HOUR / rate
    if group == "train_play_bc":
        default = 2048 if "paper" in cfg.play_bc.config_path else 256
        hidden = int(
            flags.get(
                "policy.rnn_hidden_size", _policy_int(cfg.play_bc.overrides, "rnn_hidden_size", default)
            )
        )
        step = train_step_s("play_bc", hidden, cfg.play_bc.batch_size, cfg.device)
        return CLI_STARTUP_S + cfg.play_bc.steps * step * _skip_factor(
            cfg.play_bc.config_path, cfg.play_bc.overrides
        )
    if group == "train_lmp":
        default = 2048 if "paper" in cfg.lmp.config_path else 256
        hidden = _policy_int(cfg.lmp.overrides, "decoder_hidden_size", default)
        step = train_step_s("lmp", hidden, cfg.lmp.batch_size, cfg.device)
        return CLI_STARTUP_S + cfg.lmp.steps * step * _skip_factor(cfg.lmp.config_path, cfg.lmp.overrides)
    if group == "eval":
        from lerobot_play.envs.playroom.tasks import TASK_NAMES

        e = cfg.eval
        tasks = len(TASK_NAMES) if e.task == "all" else len(e.task.split(","))
        batches = -(-e.n_episodes // e.batch_size)
        per_step = EVAL_STEP_S * (0.5 + 0.25 * e.batch_size)  # the policy call is shared by the batch
        return CLI_STARTUP_S + tasks * batches * e.episode_length * per_step
    if group == "merge":
        return MERGE_S
    return 1.0
