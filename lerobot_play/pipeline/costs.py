"""Expected running time per stage, from stage costs measured on the 2-core development boxes (CPU, no GPU).

The tables hold the stage times of the `cpu` pipeline's run of 2026-12-24 (commit 962e58b) on a 2-core AMD
EPYC Zen 5 with AVX-512 BF16, two jobs at once, one torch thread each, the configs' bf16 running as bf16
(``docs/pipeline.md``); the recurrent LMP sizes, which that run did not train, are those of a Zen 4 run
(2026-12-21). Two corrections make the plan follow the machine it runs on:

- stages whose time is env steps and Python (recording, cloned and random play, merging, evaluation) scale
  by :func:`~lerobot_play.pipeline.box_speed.env_speed_factor`, this machine's measured env step time over
  the Zen 5's;
- training stages whose ``bf16`` falls back to float32 here (no AVX-512 BF16/AMX) cost
  :data:`FLOAT32_FALLBACK_FACTOR` times more: ratios measured between a Zen 3 (AVX2, float32) and the table's
  machine, so they fold the CPU generation in with the precision.

The runner uses them for the plan (``--dry_run=true``) and the first ETA, then rescales each stage group by
how its finished stages compared with their estimates.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
from pathlib import Path

from lerobot_play.pipeline.box_speed import env_speed_factor
from lerobot_play.pipeline.config import PipelineConfig

CLI_STARTUP_S = 4.5
"""Start of a stock LeRobot CLI process: imports + dataset/policy loading (Zen 5: 4-5 s; 6-9 s on the Zen 3
and Zen 4 boxes); scaled like the env-bound stages (:func:`startup_s`)."""
RECORD_FRAMES_PER_S = 3900.0
"""Scripted play operator, frames/s (Zen 5: 57,647 frames in 19 s beside random play, 2,771 in 5 s)."""
CLONE_FRAMES_PER_S = 2200.0
"""Cloned play, 2x256 Play-BC, one worker, 64 envs (Zen 5: 216,000 frames in 104 s, 54,000 in 26 s)."""
RANDOM_FRAMES_PER_S = 2250.0
"""Random exploration, one worker (Zen 5: 216,000 frames in 101 s, 54,000 in 28 s)."""
MERGE_FRAMES_PER_S = 4300.0
"""The pipeline's in-process merge of human + generated play (``lerobot-edit-dataset --operation.type=merge``'s
code; no process start), frames/s (Zen 5: 273,600 frames in 61-65 s, 111,600 in 12-17 s, 8,171 in 1 s)."""
EVAL_STEP_S = 0.00101
"""One control step of a 2-env eval batch of the CPU LMP (MLP decoder, acting with the means, no overview
map); a batch of B envs costs ``0.5 + 0.25 B`` times that (Zen 5, 2026-12-24, beside another job: 18 tasks x
20 episodes in 5-env batches, 33-42 s per suite, median 35 s, over the 30 evals of the `cpu` run; the batch
rule was measured on the Zen 3). Each eval stage evaluates one suite, so a model's evals cost this once per
suite of ``eval.suites``."""
TRAIN_STEP_S = {
    # (policy, hidden size) -> s per step at batch 64, one torch thread, bf16, without the input skip
    ("play_bc", 64): 0.027,  # scaled by the 256-unit ratio (Zen 4: 0.055)
    ("play_bc", 256): 0.0996,  # Zen 5: 0.139 s with the skip (15,000 steps in 34m57s, another job beside it)
    ("play_bc", 512): 0.20,  # scaled (Zen 4: 0.41)
    ("play_bc", 2048): 2.5,  # scaled (Zen 4: 5.0)
    ("lmp", 64): 0.065,  # Zen 4, scaled from the AVX2 box (0.28) by the 128-unit ratio
    ("lmp", 128): 0.11,  # Zen 4: 0.14-0.17 s with the skip (7m52s-8m54s per 3,000-step stage)
    ("lmp", 256): 0.21,  # scaled
    ("lmp", 2048): 7.5,  # scaled
}
"""Measured (or, where marked, scaled from the older boxes' measurements) train step costs of recurrent
decoders."""
MLP_TRAIN_STEP_S = {
    # (policy, hidden size) -> s per step at batch 64, one torch thread, bf16, beside another job
    ("lmp", 256): 0.0164,  # Zen 5: 15,000 steps in 4m01s-4m38s per stage (15 stages, mean 4m13s)
}
"""Train step costs of goal policies with ``decoder_type="mlp"`` (the CPU recipe: 8-16-step windows, batch
64, one loader worker), measured in the 2026-12-24 `cpu` run on the 2-core AMD EPYC Zen 5."""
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
FLOAT32_FALLBACK_FACTOR = {"play_bc": 3.6, "lmp": 1.5, "lmp_mlp": 4.2}
"""Step cost where a ``bfloat16`` config trains in float32 instead (a CPU without AVX-512 BF16/AMX, see
:mod:`lerobot_play.policies.common.precision`) over the table's bf16 cost, measured on a 2-core AMD EPYC Zen
3 (AVX2), two jobs at once, one torch thread each: Play-BC 2x256 with the skip 0.50 s/step (2026-12-22; Zen 5
bf16: 0.139); the CPU LMP recipe (``lmp_mlp``) 0.066-0.075 s/step (2026-12-23; Zen 5 bf16: 0.0165); LMP
2x128 RNN 0.24 s/step (Zen 4 bf16: 0.16-0.18). Each folds the CPU generation in with the precision: a
measured ratio of two machines, not a model of either."""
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
    this CPU (no bf16 fast path; ``mlp``: the factor of an MLP decoder's costs)."""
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
    if device != "cpu" or dtype is None:
        return factor
    from lerobot_play.policies.common.precision import autocast_supported

    fallback = FLOAT32_FALLBACK_FACTOR[f"{policy}_mlp" if mlp else policy]
    return factor if autocast_supported("cpu", dtype) else factor * fallback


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


def startup_s() -> float:
    """:data:`CLI_STARTUP_S` on this machine (scaled by :func:`env_speed_factor`: both are Python-bound)."""
    return CLI_STARTUP_S * env_speed_factor()


def estimate_s(group: str, cfg: PipelineConfig, command: list[str]) -> float:
    """Expected seconds of one stage of ``group`` (see :mod:`lerobot_play.pipeline.stages`)."""
    flags = dict(arg[2:].split("=", 1) for arg in command if arg.startswith("--") and "=" in arg)
    if group == "record":
        return startup_s() + cfg.human.minutes * 60 * 30 / RECORD_FRAMES_PER_S * env_speed_factor()
    if group in ("cloned", "random"):
        rate = CLONE_FRAMES_PER_S if group == "cloned" else RANDOM_FRAMES_PER_S
        return startup_s() + float(flags["hours"]) * FRAMES_PER_HOUR / rate * env_speed_factor()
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
        return startup_s() + p.steps * step * factor * _play_bc_threads_factor(cfg)
    if group == "train_lmp":
        lmp = cfg.lmp
        default = 2048 if "paper" in lmp.config_path else 256
        with contextlib.suppress(TypeError, ValueError):
            default = int(_train_config(lmp.config_path)[0].get("decoder_hidden_size", default))
        hidden = _policy_int(lmp.overrides, "decoder_hidden_size", default)
        mlp = _decoder_type(lmp.config_path, lmp.overrides) == "mlp"
        step = train_step_s("lmp", hidden, lmp.batch_size, cfg.device, mlp)
        factor = _config_factor("lmp", lmp.config_path, lmp.overrides, cfg.device, mlp)
        return startup_s() + lmp.steps * step * factor  # threads: see TWO_THREAD_SPEEDUP
    if group == "eval":
        from lerobot_play.envs.playroom.tasks import TASK_NAMES

        e = cfg.eval
        tasks = len(TASK_NAMES) if e.task == "all" else len(e.task.split(","))
        batches = -(-e.n_episodes // e.batch_size)
        per_step = EVAL_STEP_S * (0.5 + 0.25 * e.batch_size)  # the policy call is shared by the batch
        return startup_s() + tasks * batches * e.episode_length * per_step * env_speed_factor()
    if group == "merge":
        match = re.search(r"_(\d+(?:\.\d+)?)h_", " ".join(command))
        frames = cfg.human.minutes * 60 * 30 + (float(match.group(1)) * FRAMES_PER_HOUR if match else 0.0)
        return frames / MERGE_FRAMES_PER_S * env_speed_factor()  # in-process: no start-up
    return 1.0
