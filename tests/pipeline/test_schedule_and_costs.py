"""The runner starts the ready stage with the longest chain ahead of it first; estimates count Play-BC layers,
the float32 fallback of bfloat16 configs and a lone Play-BC's second torch thread."""

from dataclasses import replace
from pathlib import Path

import pytest

from lerobot_play.pipeline import costs
from lerobot_play.pipeline.costs import CLI_STARTUP_S, FLOAT32_FALLBACK_FACTOR, TWO_THREAD_SPEEDUP, estimate_s
from lerobot_play.pipeline.runner import Runner
from lerobot_play.pipeline.stages import build_stages
from lerobot_play.policies.common import precision
from lerobot_play.scripts.pipeline import parse

CPU = Path(__file__).resolve().parents[2] / "configs" / "pipeline" / "cpu.json"
TRAIN_STAGES = (("train_play_bc", "train_play_bc"), ("train_lmp", "train_lmp_human_seed0"))


def _sweep_config(out: Path, jobs: int):
    cfg = parse([f"--config_path={CPU}", f"--output_dir={out}", "--play_bc.capacities=[1x256]"])
    return replace(cfg, jobs=jobs)


def _run_order(cfg, out: Path) -> list[str]:
    stages, conditions = build_stages(cfg, out)
    runner = Runner(cfg, out, stages, conditions, say=lambda *_: None)
    order: list[str] = []

    def execute(stage, decision):  # stands in for the stage's process; the scheduling is the real one
        order.append(stage.name)
        return 0.0

    runner._execute = execute
    runner.run()
    assert sorted(order) == sorted(s.name for s in stages)
    return order


def test_longest_chain_starts_first(tmp_path):
    order = _run_order(_sweep_config(tmp_path, jobs=1), tmp_path)
    position = {name: i for i, name in enumerate(order)}
    # both Play-BC trainings (each ahead of a clone, a merge and 3 LMP models) go before the human-only
    # LMPs, which are listed earlier in the stage graph but have the shortest chains
    assert position["train_play_bc"] == 1 and position["train_play_bc_1x256"] == 2
    assert position["train_play_bc_1x256"] < min(p for n, p in position.items() if n.startswith("train_lmp"))


def test_play_bc_estimate_scales_with_layers(tmp_path):
    cfg = _sweep_config(tmp_path, jobs=2)
    stages = {s.name: s for s in build_stages(cfg, tmp_path)[0]}
    two, one = (
        estimate_s("train_play_bc", cfg, stages[n].command) for n in ("train_play_bc", "train_play_bc_1x256")
    )
    assert abs((one - CLI_STARTUP_S) * 2 - (two - CLI_STARTUP_S)) < 1e-6


@pytest.mark.parametrize("supported", [True, False])
def test_training_estimates_count_the_float32_fallback(tmp_path, monkeypatch, supported):
    cfg = _sweep_config(tmp_path, jobs=2)  # both train configs ask for bfloat16
    stages = {s.name: s for s in build_stages(cfg, tmp_path)[0]}
    monkeypatch.setattr(precision, "autocast_supported", lambda device, dtype: True)
    bf16 = {g: estimate_s(g, cfg, stages[n].command) for g, n in TRAIN_STAGES}
    monkeypatch.setattr(precision, "autocast_supported", lambda device, dtype: supported)
    now = {g: estimate_s(g, cfg, stages[n].command) for g, n in TRAIN_STAGES}
    # Play-BC's recurrent cost pays the fallback; the CPU LMP's MLP decoder cost is measured in float32
    factor = 1.0 if supported else FLOAT32_FALLBACK_FACTOR["play_bc"]
    assert now["train_play_bc"] - CLI_STARTUP_S == pytest.approx(
        (bf16["train_play_bc"] - CLI_STARTUP_S) * factor
    )
    assert now["train_lmp"] == pytest.approx(bf16["train_lmp"])
    rnn = replace(cfg, lmp=replace(cfg.lmp, overrides=[*cfg.lmp.overrides, "--policy.decoder_type=rnn"]))
    command = stages["train_lmp_human_seed0"].command
    monkeypatch.setattr(precision, "autocast_supported", lambda device, dtype: True)
    rnn_bf16 = estimate_s("train_lmp", rnn, command)
    monkeypatch.setattr(precision, "autocast_supported", lambda device, dtype: supported)
    factor = 1.0 if supported else FLOAT32_FALLBACK_FACTOR["lmp"]
    assert estimate_s("train_lmp", rnn, command) - CLI_STARTUP_S == pytest.approx(
        (rnn_bf16 - CLI_STARTUP_S) * factor
    )
    # a float32 config never pays the factor, whatever the machine
    f32 = replace(
        cfg, lmp=replace(cfg.lmp, overrides=[*cfg.lmp.overrides, "--accelerator.mixed_precision=no"])
    )
    assert estimate_s("train_lmp", f32, stages["train_lmp_human_seed0"].command) == pytest.approx(
        bf16["train_lmp"]
    )


def test_repeated_policy_flags_count_as_lerobot_train_reads_them(tmp_path):
    cfg = _sweep_config(tmp_path, jobs=2)
    stages = {s.name: s for s in build_stages(cfg, tmp_path)[0]}
    command = stages["train_play_bc"].command

    def estimate(*flags: str) -> float:
        play_bc = replace(cfg.play_bc, overrides=[*cfg.play_bc.overrides, *flags])
        return estimate_s("train_play_bc", replace(cfg, play_bc=play_bc), command)

    # draccus applies the last of repeated flags; so do the estimates (layers scale the step cost)
    assert estimate("--policy.decoder_num_layers=4", "--policy.decoder_num_layers=1") == pytest.approx(
        estimate("--policy.decoder_num_layers=1")
    )
    assert estimate("--policy.decoder_num_layers=4", "--policy.decoder_num_layers=1") < estimate(
        "--policy.decoder_num_layers=4"
    )


@pytest.mark.parametrize(
    ("jobs", "threads", "cores", "speedup"), [(1, 2, 2, True), (2, 2, 2, False), (1, 1, 2, False)]
)
def test_play_bc_estimate_counts_a_second_thread(tmp_path, monkeypatch, jobs, threads, cores, speedup):
    monkeypatch.setattr(costs.os, "cpu_count", lambda: cores)
    base = _sweep_config(tmp_path, jobs=2)
    stages = {s.name: s for s in build_stages(base, tmp_path)[0]}
    cfg = replace(base, jobs=jobs, torch_threads=threads)
    for group, name in TRAIN_STAGES:
        one, now = (estimate_s(group, c, stages[name].command) - CLI_STARTUP_S for c in (base, cfg))
        # only Play-BC's gain was measured; two jobs of two threads each oversubscribe two cores
        expected = one / TWO_THREAD_SPEEDUP if speedup and group == "train_play_bc" else one
        assert now == pytest.approx(expected)


def test_the_cpu_lmp_is_planned_at_its_measured_mlp_step_cost(tmp_path):
    cfg = _sweep_config(tmp_path, jobs=2)  # configs/train_lmp_cpu.json: decoder_type=mlp, 256 units
    command = {s.name: s for s in build_stages(cfg, tmp_path)[0]}["train_lmp_human_seed0"].command
    step = costs.MLP_TRAIN_STEP_S[("lmp", 256)]
    assert estimate_s("train_lmp", cfg, command) == pytest.approx(CLI_STARTUP_S + cfg.lmp.steps * step)
    rnn = replace(cfg, lmp=replace(cfg.lmp, overrides=[*cfg.lmp.overrides, "--policy.decoder_type=rnn"]))
    assert estimate_s("train_lmp", rnn, command) > estimate_s("train_lmp", cfg, command)  # 2x256 LSTM
