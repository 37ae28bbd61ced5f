"""The runner starts the ready stage with the longest chain ahead of it first, and the plan and the ETA are
that schedule simulated (each group rescaled by its finished stages); estimates count Play-BC layers, the
float32 fallback of bfloat16 configs and a lone Play-BC's second torch thread."""

from dataclasses import replace
from pathlib import Path

import pytest

from lerobot_play.pipeline import costs
from lerobot_play.pipeline.costs import CLI_STARTUP_S, FLOAT32_FALLBACK_FACTOR, TWO_THREAD_SPEEDUP, estimate_s
from lerobot_play.pipeline.runner import Runner
from lerobot_play.pipeline.schedule import critical_path_s, makespan_s
from lerobot_play.pipeline.stages import Stage, build_stages
from lerobot_play.pipeline.state import Decision
from lerobot_play.policies.common import precision
from lerobot_play.scripts.pipeline import parse

CPU = Path(__file__).resolve().parents[2] / "configs" / "pipeline" / "cpu.json"
TRAIN_STAGES = (("train_play_bc", "train_play_bc"), ("train_lmp", "train_lmp_human_seed0"))


@pytest.fixture(autouse=True)
def _reference_machine(monkeypatch):
    """Plans as on the cost tables' machine, whatever this one's env step costs."""
    monkeypatch.setattr(costs, "env_speed_factor", lambda: 1.0)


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
    # each pays its measured fallback: Play-BC's recurrent one, the CPU LMP's MLP decoder its own
    for group, key in (("train_play_bc", "play_bc"), ("train_lmp", "lmp_mlp")):
        factor = 1.0 if supported else FLOAT32_FALLBACK_FACTOR[key]
        assert now[group] - CLI_STARTUP_S == pytest.approx((bf16[group] - CLI_STARTUP_S) * factor)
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


def _stage(name: str, deps=(), group: str = "g") -> Stage:
    return Stage(name=name, kind="command", output=Path(name), deps=list(deps), command=[], group=group)


def test_the_plan_is_the_runners_schedule_not_the_stage_time_over_the_jobs():
    # a 10 s chain a -> b -> c beside three 2 s stages: 2 jobs cannot beat the chain
    stages = [_stage("a"), _stage("b", ["a"]), _stage("c", ["b"]), _stage("x"), _stage("y"), _stage("z")]
    durations = {"a": 4.0, "b": 3.0, "c": 3.0, "x": 2.0, "y": 2.0, "z": 2.0}
    priority = critical_path_s(stages, durations)
    assert priority["a"] == 10.0 and priority["b"] == 6.0
    assert makespan_s(stages, durations, 1, priority) == 16.0  # one job: the sum
    assert makespan_s(stages, durations, 2, priority) == 10.0  # sum / jobs would say 8
    # longest chain first matters: started last, the chain would end at 2 + 10 = 12 on 2 jobs
    backwards = {n: -p for n, p in priority.items()}
    assert makespan_s(stages, durations, 2, backwards) == 12.0


def test_running_stages_hold_their_slots_and_finished_ones_are_not_rerun():
    stages = [_stage("a"), _stage("b", ["a"]), _stage("c")]
    durations = {"a": 5.0, "b": 1.0, "c": 2.0}
    priority = critical_path_s(stages, durations)
    assert makespan_s(stages, durations, 1, priority, done=["a"], running={"c": 0.5}) == 1.5
    assert makespan_s(stages, durations, 1, priority, done=["a", "b", "c"]) == 0.0
    with pytest.raises(ValueError, match=r"stages \['b'\] wait on deps"):
        makespan_s([_stage("b", ["gone"])], {"b": 1.0}, 1, {"b": 1.0})
    with pytest.raises(ValueError, match="jobs: expected >= 1, got 0"):
        makespan_s(stages, durations, 0, priority)


def test_the_eta_rescales_each_group_by_its_own_finished_stages(tmp_path):
    cfg = _sweep_config(tmp_path, jobs=2)
    stages, conditions = build_stages(cfg, tmp_path)
    runner = Runner(cfg, tmp_path, stages, conditions, say=lambda *_: None)
    est = runner.estimates
    runner.finished += ["record", "train_lmp_human_seed0"]
    runner.actual.update(
        {"record": 2 * est["record"], "train_lmp_human_seed0": 0.25 * est["train_lmp_human_seed0"]}
    )
    scaled = runner.rescaled_estimates()
    assert scaled["train_lmp_human_seed1"] == pytest.approx(0.25 * est["train_lmp_human_seed1"])
    overall = (runner.actual["record"] + runner.actual["train_lmp_human_seed0"]) / (
        est["record"] + est["train_lmp_human_seed0"]
    )
    assert scaled["train_play_bc"] == pytest.approx(overall * est["train_play_bc"])  # no Play-BC has run
    unfinished = [s for s in stages if s.name not in runner.finished]
    eta = runner.eta_s()
    assert eta == pytest.approx(makespan_s(stages, scaled, 2, runner.priority, runner.finished))
    assert eta < sum(scaled[s.name] for s in unfinished)


def test_stages_that_end_together_free_their_slots_together():
    # s0 and s2 end at 3 s together (s1 at 3 s too): the runner picks from all their dependents at once
    stages = [
        _stage("s0"),
        _stage("s1", ["s0"]),
        _stage("s2"),
        _stage("s3", ["s0", "s2"]),
        _stage("s4", ["s1"]),
        _stage("s5", ["s1"]),
        _stage("s6", ["s3", "s4"]),
    ]
    durations = {"s0": 2.0, "s1": 1.0, "s2": 3.0, "s3": 1.0, "s4": 3.0, "s5": 3.0, "s6": 1.0}
    assert makespan_s(stages, durations, 2, critical_path_s(stages, durations)) == 8.0


def test_a_resumed_stage_does_not_rescale_its_group(tmp_path):
    cfg = _sweep_config(tmp_path, jobs=2)
    stages, conditions = build_stages(cfg, tmp_path)
    runner = Runner(cfg, tmp_path, stages, conditions, say=lambda *_: None)
    est = runner.estimates
    runner.decisions = {"train_lmp_human_seed0": Decision.RESUME}
    runner.finished.append("train_lmp_human_seed0")
    runner.actual["train_lmp_human_seed0"] = 0.05 * est["train_lmp_human_seed0"]  # only its last minutes
    assert runner.rescaled_estimates()["train_lmp_human_seed1"] == est["train_lmp_human_seed1"]


def test_env_bound_stages_scale_with_this_machines_env_step_and_training_does_not(tmp_path, monkeypatch):
    cfg = _sweep_config(tmp_path, jobs=2)
    stages = {s.name: s for s in build_stages(cfg, tmp_path)[0]}
    names = {
        "record": "record",
        "cloned": "cloned_2h_60s",
        "merge": "merge_human_cloned_2h_60s",
        "eval": "eval_human_seed0_neutral",
        "train_lmp": "train_lmp_human_seed0",
    }
    base = {g: estimate_s(g, cfg, stages[n].command) for g, n in names.items()}
    monkeypatch.setattr(costs, "env_speed_factor", lambda: 2.0)
    slow = {g: estimate_s(g, cfg, stages[n].command) for g, n in names.items()}
    for group in ("record", "cloned", "merge", "eval"):  # start-up included: it is Python-bound too
        assert slow[group] == pytest.approx(2 * base[group])
    # training pays only the slower start-up
    assert slow["train_lmp"] - base["train_lmp"] == pytest.approx(CLI_STARTUP_S)


def test_the_env_probe_times_real_steps():
    from lerobot_play.pipeline.box_speed import env_step_us

    assert 20.0 < env_step_us(steps=20, reps=2) < 20_000.0  # microseconds per MuJoCo control step
