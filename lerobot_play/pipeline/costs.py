"""Expected running time per stage, from costs measured on the 2-core development box (CPU, no GPU).

The numbers are the stage times of the `cpu` pipeline's run of 2026-12-21 (commit be19fd3) on a 2-core AMD EPYC
with AVX-512 (Zen 4), two jobs at once, one torch thread each (see ``docs/pipeline.md``). Other CPUs differ:
where the configs' ``bf16`` mixed precision falls back to float32 (no AVX-512 BF16/AMX) training steps cost
:data:`FLOAT32_FALLBACK_FACTOR` times more (measured on a Zen 3 EPYC, 2026-12-22). The runner uses them for the plan
(``--dry_run=true``) and the first ETA, then rescales the ETA by the measured/estimated ratio of the stages
done so far.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
from pathlib import Path

from lerobot_play.pipeline.config import PipelineConfig

CLI_STARTUP_S = 8.0
"""Start of a stock LeRobot CLI process: imports + dataset/policy loading (measured 6-9 s)."""
RECORD_FRAMES_PER_S = 1300.0
"""Scripted play operator, frames/s (measured: 57,600 frames in 48 s)."""
CLONE_FRAMES_PER_S = 1100.0
"""Cloned play, 2x256 Play-BC, one worker, 64 envs (measured: 54,000 frames in 53 s)."""
RANDOM_FRAMES_PER_S = 1000.0
"""Random exploration, one worker (measured 1,000-1,700)."""
MERGE_FRAMES_PER_S = 2300.0
"""``lerobot-edit-dataset --operation.type=merge`` of human + generated play (measured: 111,600 frames in
23 s, 273,600 in 121 s)."""
EVAL_STEP_S = 0.0067
"""One control step of a 2-env eval batch of the CPU LMP (MLP decoder, acting with the means); a batch of B
envs costs ``0.5 + 0.25 B`` times that (measured 2026-12-23 on the 2-core Zen 3 EPYC beside another job:
18 tasks x 20 episodes in 5-env batches, 160-275 s per suite, median 214 s, over 14 evals of LMP and GCBC
on the neutral and the play suite; docs/experiments/2026-12-23-acting-with-the-mean.md). Each eval stage
evaluates one suite, so a model's evals cost this once per suite of ``eval.suites``."""
TRAIN_STEP_S = {
    # (policy, hidden size) -> s per step at batch 64, one torch thread, bf16, without the input skip
    ("play_bc", 64): 0.055,  # scaled from the AVX2 box (0.17) by the 256-unit ratio
    ("play_bc", 256): 0.20,  # measured 0.28 s with the skip (15,000 steps in 70m44s, another job beside it)
    ("play_bc", 512): 0.41,  # scaled
    ("play_bc", 2048): 5.0,  # scaled
    ("lmp", 64): 0.065,  # scaled from the AVX2 box (0.28) by the 128-unit ratio
    ("lmp", 128): 0.11,  # measured 0.14-0.17 s with the skip (7m52s-8m54s per 3,000-step stage)
    ("lmp", 256): 0.21,  # scaled
    ("lmp", 2048): 7.5,  # scaled
}
"""Measured (or, where marked, scaled from the older box's measurements) train step costs of recurrent
decoders."""
MLP_TRAIN_STEP_S = {
    # (policy, hidden size) -> s per step at batch 64, one torch thread, float32 (the bf16 fallback)
    ("lmp", 256): 0.07,  # measured 0.066-0.075 s beside one other job (0.09 beside 2-4)
}
"""Train step costs of goal policies with ``decoder_type="mlp"`` (the CPU recipe: 8-16-step windows, batch
64), measured on 2026-12-23 on the 2-core AMD EPYC Zen 3 (AVX2), where the configs' bf16 falls back to
float32, two jobs at once: already the float32 cost, so :data:`FLOAT32_FALLBACK_FACTOR` does not apply
(on a CPU with a bf16 fast path the estimate is this float32 cost, not measured there)."""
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
FLOAT32_FALLBACK_FACTOR = {"play_bc": 1.8, "lmp": 1.5}
"""Step cost where a ``bfloat16`` config trains in float32 instead (a CPU without AVX-512 BF16/AMX, see
:mod:`lerobot_play.policies.common.precision`) over the table's bf16 cost: measured on 2026-12-22 on a
2-core AMD EPYC Zen 3 (AVX2), two jobs at once, one torch thread each: Play-BC 2x256 0.50 s/step (Zen 4,
bf16: 0.28), 1x256 0.25 s/step, LMP 2x128 0.24 s/step (Zen 4: 0.16-0.18). It folds the CPU generation in
with the precision: a measured ratio of two machines, not a model of either."""
TWO_THREAD_SPEEDUP = 1.8
"""Play-BC step speed with two torch threads and no other job (``--jobs=1 --torch_threads=2``) over the
table's one thread beside another job: 2x256, float32, 0.25-0.31 vs 0.50 s/step on the 2-core Zen 3 EPYC
(2026-12-22). Not measured for LMP (smaller matrices), so LMP estimates ignore the thread count, nor for
more than two threads, which are planned as two."""
FRAMES_PER_HOUR = 30 * 3600


def _flag(overrides: list[str], key: str) -> str | None:
    """The value of ``--<key>=`` in ``overrides``: the last such flag, which is the one that
    ``lerobot-train`` (draccus) applies; None without one."""
    value = None
    for flag in overrides:
        if flag.startswith(f"--{key}="):
            value = flag.split("=", 1)[1]
    return value


def _policy_flag(overrides: list[str], key: str) -> str | None:
    """The value of the last ``--policy.<key>=`` in ``overrides``; None without one."""
    return _flag(overrides, f"policy.{key}")


def _policy_int(overrides: list[str], key: str, default: int) -> int:
    """The integer ``--policy.<key>=N`` of ``overrides`` (the last such flag), else ``default``."""
    value = _policy_flag(overrides, key)
    return default if value is None else int(value)


def _train_config(config_path: str) -> tuple[dict, dict]:
    """The ``policy`` and ``accelerator`` sections of a training stage's ``lerobot-train`` override file
    (empty where the file or a section is missing or not a JSON object)."""
    try:
        config = json.loads(Path(config_path).read_text())
        if not isinstance(config, dict):
            config = {}
    except (OSError, ValueError, AttributeError):
        config = {}
    policy_cfg, accelerator = config.get("policy"), config.get("accelerator")
    return (
        policy_cfg if isinstance(policy_cfg, dict) else {},
        accelerator if isinstance(accelerator, dict) else {},
    )


def _decoder_type(config_path: str, overrides: list[str]) -> str:
    """A goal policy stage's ``decoder_type``: its last ``--policy.decoder_type=`` override, else its config
    file's, else the policies' default ``"rnn"``."""
    return _policy_flag(overrides, "decoder_type") or str(
        _train_config(config_path)[0].get("decoder_type", "rnn")
    )


def _config_factor(
    policy: str, config_path: str, overrides: list[str], device: str, mlp: bool = False
) -> float:
    """The step-cost factor of a training stage's config (its ``lerobot-train`` override file, read once,
    and its overrides): :data:`INPUT_SKIP_FACTOR` when ``input_skip_size`` > 0, times
    :data:`FLOAT32_FALLBACK_FACTOR` when its ``accelerator.mixed_precision=bf16`` falls back to float32 on
    this CPU (no bf16 recurrent kernels) and its cost is a recurrent one (``mlp``: the measured MLP costs
    are float32 ones already)."""
    policy_cfg, accelerator = _train_config(config_path)
    try:
        skip = int(policy_cfg.get("input_skip_size", 0))
    except (TypeError, ValueError):
        skip = 0
    factor = INPUT_SKIP_FACTOR if _policy_int(overrides, "input_skip_size", skip) > 0 else 1.0
    precision = _flag(overrides, "accelerator.mixed_precision") or str(
        accelerator.get("mixed_precision", "no")
    )
    dtype = {"bf16": "bfloat16", "fp16": "float16"}.get(precision)
    if device != "cpu" or dtype is None or mlp:
        return factor
    from lerobot_play.policies.common.precision import autocast_supported

    return factor if autocast_supported("cpu", dtype) else factor * FLOAT32_FALLBACK_FACTOR[policy]


def _play_bc_threads_factor(cfg: PipelineConfig) -> float:
    """1 / :data:`TWO_THREAD_SPEEDUP` for a Play-BC stage given two or more torch threads without
    oversubscribing the CPU, else 1 (the table's costs are for one thread each)."""
    if cfg.device != "cpu" or cfg.torch_threads < 2:
        return 1.0
    if cfg.jobs * cfg.torch_threads > (os.cpu_count() or 1):
        return 1.0
    return 1.0 / TWO_THREAD_SPEEDUP


def train_step_s(policy: str, hidden: int, batch_size: int, device: str = "cpu", mlp: bool = False) -> float:
    """Per-step cost: the measured size nearest ``hidden`` (log scale), scaled by width^2 and batch size;
    ``mlp``: of an MLP decoder (:data:`MLP_TRAIN_STEP_S`, CPU only)."""
    table = (
        MLP_TRAIN_STEP_S if mlp and device == "cpu" else TRAIN_STEP_S if device == "cpu" else GPU_TRAIN_STEP_S
    )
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
                "policy.decoder_hidden_size",
                _policy_int(cfg.play_bc.overrides, "decoder_hidden_size", default),
            )
        )
        layers = int(
            flags.get(
                "policy.decoder_num_layers", _policy_int(cfg.play_bc.overrides, "decoder_num_layers", 2)
            )
        )
        step = train_step_s("play_bc", hidden, cfg.play_bc.batch_size, cfg.device) * layers / 2
        p = cfg.play_bc
        factor = _config_factor("play_bc", p.config_path, p.overrides, cfg.device)
        return CLI_STARTUP_S + p.steps * step * factor * _play_bc_threads_factor(cfg)
    if group == "train_lmp":
        lmp = cfg.lmp
        default = 2048 if "paper" in lmp.config_path else 256
        with contextlib.suppress(TypeError, ValueError):
            default = int(_train_config(lmp.config_path)[0].get("decoder_hidden_size", default))
        hidden = _policy_int(lmp.overrides, "decoder_hidden_size", default)
        mlp = _decoder_type(lmp.config_path, lmp.overrides) == "mlp"
        step = train_step_s("lmp", hidden, lmp.batch_size, cfg.device, mlp)
        factor = _config_factor("lmp", lmp.config_path, lmp.overrides, cfg.device, mlp)
        return CLI_STARTUP_S + lmp.steps * step * factor  # threads: see TWO_THREAD_SPEEDUP
    if group == "eval":
        from lerobot_play.envs.playroom.tasks import TASK_NAMES

        e = cfg.eval
        tasks = len(TASK_NAMES) if e.task == "all" else len(e.task.split(","))
        batches = -(-e.n_episodes // e.batch_size)
        per_step = EVAL_STEP_S * (0.5 + 0.25 * e.batch_size)  # the policy call is shared by the batch
        return CLI_STARTUP_S + tasks * batches * e.episode_length * per_step
    if group == "merge":
        match = re.search(r"_(\d+(?:\.\d+)?)h_", " ".join(command))
        frames = cfg.human.minutes * 60 * 30 + (float(match.group(1)) * FRAMES_PER_HOUR if match else 0.0)
        return CLI_STARTUP_S + frames / MERGE_FRAMES_PER_S
    return 1.0
