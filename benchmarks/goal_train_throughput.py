"""GCBC and LMP training throughput on the CPU recipe: lerobot-train's data path, windows in RAM, FLOPs.

Records real scripted play (``lerobot-play record``, default 10 min, seed 0: the ``behaviour`` /
``attempt_index`` columns that ``goal_relabelling="attempts"`` needs), then for each of
``configs/train_{gcbc,lmp}_cpu.json`` (MLP decoder 2 x 256, Gaussian head, windows 8-16, batch 64,
``mixed_precision=bf16``) times, interleaved in rounds so machine noise hits all alike:

- **real**: what ``lerobot-train`` runs: ``make_train_eval_datasets``, ``make_dataloaders``
  (``EpisodeAwareSampler`` + ``DataLoader``), the preprocessor, the policy's attempt relabelling and RAM
  window gather, and ``lerobot_train.update_policy`` (Accelerate autocast, backward, clip, Adam step);
- **in-memory**: the same model and ``update_policy`` on windows cut beforehand by the same gather (same
  start redraw, lengths and goal cuts) and held as (B, T, D) tensors;
- **DataLoader alone**: as many batches pulled from the same loader with no update;
- **the loader's bound**: what the main process itself pays per batch besides the update, however fast the
  workers are: taking a batch that is ready (``next()`` after a busy wait of twice the DataLoader-alone time,
  so the worker has finished it: with workers, unpickling the batch, one file-descriptor handoff per tensor
  through Python's ``resource_sharer``; with ``num_workers=0``, the whole assembly), the preprocessor, and the
  policy's RAM window gather. ``goal_loader_bound = in-memory / (in-memory + these)`` is the highest
  ``goal_loader_efficiency`` the stock data path allows for this update on this box;
- **roofline**: ``torch.mm`` of the decoder's hidden layer, (B x mean T, 256) @ (256, 256), at the dtype
  the update runs in, on ``torch.get_num_threads()`` threads (``--threads``), once per round (median).

FLOPs per update are counted analytically from the shapes every ``nn.Linear`` / ``nn.LSTM`` sees in the
update (forward hooks; backward = weight grads + input grads where the input needs them; padded slots
count: they are computed). ``FlopCounterMode`` is printed beside it: it counts the Linears but not
oneDNN's fused LSTM. Then one update is timed in float32 and in bf16 autocast forced past the policies'
fallback (:mod:`~lerobot_play.policies.common.precision`), and the mm in bf16, to show which dtype the
config's ``mixed_precision=bf16`` runs in on this CPU and whether bf16 would be faster.

Prints samples/s per path, ``goal_loader_bound`` (above), ``goal_loader_efficiency=<real / in-memory>`` and
``goal_train_flop_utilization=<counted FLOP/s of the real path / roofline>`` per policy.

Usage: ``PYTHONPATH=. .venv/bin/python benchmarks/goal_train_throughput.py [--minutes=10] [--steps=30]
[--threads=N] [--num_workers=N] [--root=DIR]``
"""

from __future__ import annotations

import argparse
import copy
import itertools
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("HF_HUB_DISABLE_TELEMETRY", "1")

import torch  # noqa: E402
from torch import nn  # noqa: E402

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
WARMUP_STEPS = 3
DTYPES = {"bf16": torch.bfloat16, "fp16": torch.float16}


def record(root: Path, minutes: float) -> None:
    """Scripted play with its attempts, exactly as ``lerobot-play record`` writes it."""
    cmd = [sys.executable, "-m", "lerobot_play.cli", "record", f"--output_dir={root}", f"--minutes={minutes}"]
    subprocess.run([*cmd, "--seed=0"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def build(name: str, root: Path, batch_size: int, num_workers: int | None):
    """Config, dataset, policy, processors, optimizer and loader, built as ``lerobot-train`` builds them."""
    from lerobot.configs.train import TrainPipelineConfig
    from lerobot.datasets import make_train_eval_datasets
    from lerobot.distributed import ParallelDims, make_accelerator
    from lerobot.optim.factory import make_optimizer_and_scheduler
    from lerobot.policies.factory import make_policy, make_pre_post_processors
    from lerobot.scripts.lerobot_train import make_dataloaders

    import lerobot_play  # noqa: F401  (registers gcbc, lmp)

    cli_args = [
        f"--dataset.repo_id=local/{root.name}",
        f"--dataset.root={root}",
        f"--batch_size={batch_size}",
    ]
    cli_args += ["--dataset.video_backend=pyav", f"--output_dir={root.parent / ('out_' + name)}"]
    if num_workers is not None:
        cli_args.append(f"--num_workers={num_workers}")
    # what `lerobot-train --config_path=configs/train_<name>_cpu.json <cli_args>` parses
    cfg = TrainPipelineConfig.from_pretrained(str(CONFIGS / f"train_{name}_cpu.json"), cli_args=cli_args)
    cfg.validate()
    accelerator = make_accelerator(cfg)
    dims = ParallelDims.from_config(cfg.parallelism, accelerator.num_processes, accelerator.device.type)
    dataset, _ = make_train_eval_datasets(cfg)
    policy = make_policy(cfg.policy, ds_meta=dataset.meta, rename_map=cfg.rename_map)
    pre, _ = make_pre_post_processors(cfg.policy, dataset_stats=dataset.meta.stats)
    optimizer, scheduler = make_optimizer_and_scheduler(cfg, policy)
    loader, _ = make_dataloaders(cfg, dataset, None, 0, dims)
    return cfg, dataset, policy, pre, optimizer, scheduler, accelerator, loader


def windows_in_ram(policy, batch: dict) -> dict:
    """The (B, T, D) windows the policy's attempt relabelling cuts for a loader batch, as a windowed batch."""
    from lerobot_play.policies.common.windows import INDEX_KEY, PAD_MASK_KEY

    if policy.window_source is None:
        raise RuntimeError(f"{policy.name} was built without dataset_meta: no training windows in RAM")
    win, _ = policy.window_source.gather(batch[INDEX_KEY])
    return {**win.values, PAD_MASK_KEY: win.is_pad}


def busy_wait(seconds: float) -> None:
    """Keep this core busy for ``seconds`` (as an update would), so a loader worker fills its queue."""
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        pass


def main_process_costs(policy, pre, batches, loader_s: float, n: int = 20) -> tuple[float, float, float]:
    """Median seconds the main process spends per batch outside the update: (taking a ready batch from the
    loader, the preprocessor, the policy's window gather). ``batches`` is the epoch-after-epoch iterator,
    ``loader_s`` the DataLoader-alone time per batch."""
    take, prep, gather = [], [], []
    for _ in range(n):
        busy_wait(max(2 * loader_s, 0.005))
        t0 = time.perf_counter()
        batch = next(batches)
        t1 = time.perf_counter()
        batch = pre(batch)
        t2 = time.perf_counter()
        windows_in_ram(policy, batch)
        t3 = time.perf_counter()
        take.append(t1 - t0)
        prep.append(t2 - t1)
        gather.append(t3 - t2)
    return statistics.median(take), statistics.median(prep), statistics.median(gather)


def counted_flops(policy: nn.Module, batch: dict) -> tuple[int, int]:
    """(analytic, FlopCounterMode) FLOPs of one forward + backward of ``policy`` on ``batch``."""
    from torch.utils.flop_counter import FlopCounterMode

    total = [0]

    def linear(module, inputs, _):
        x = inputs[0]
        fwd = 2 * (x.numel() // module.in_features) * module.in_features * module.out_features
        total[0] += fwd * (3 if x.requires_grad else 2)

    def lstm(module, inputs, _):
        x = inputs[0]  # (B, T, in), batch_first
        rows, gates, h = x.shape[0] * x.shape[1], 4 * module.hidden_size, module.hidden_size
        fwd = 2 * rows * gates * (module.input_size + h)
        grad_in = 2 * rows * gates * (module.input_size if x.requires_grad else 0)
        total[0] += fwd + fwd + 2 * rows * gates * h + grad_in  # forward, weight grads, h and x grads

    hooks = [
        m.register_forward_hook(linear if isinstance(m, nn.Linear) else lstm)
        for m in policy.modules()
        if isinstance(m, nn.Linear | nn.LSTM)
    ]
    with FlopCounterMode(display=False) as counter:
        loss, _ = policy(batch)
        loss.backward()
    for hook in hooks:
        hook.remove()
    policy.zero_grad(set_to_none=True)
    return total[0], counter.get_total_flops()


def mm_flops_per_s(m: int, k: int, n: int, dtype: torch.dtype, seconds: float = 0.2) -> float:
    """FLOP/s of one ``torch.mm`` (m, k) @ (k, n) in ``dtype``: the median call over ``seconds`` (>= 3 calls;
    the median, not the best, as the updates' times are means under the same machine load)."""
    a, b = torch.randn(m, k).to(dtype), torch.randn(k, n).to(dtype)
    torch.mm(a, b)
    times, end = [], time.perf_counter() + seconds
    while len(times) < 3 or time.perf_counter() < end:
        t0 = time.perf_counter()
        torch.mm(a, b)
        times.append(time.perf_counter() - t0)
    return 2 * m * k * n / statistics.median(times)


def time_shares(step, batches: list[dict]) -> str:
    """Where the in-memory updates' CPU time goes (``torch.profiler``, self time): GEMMs, fused RNN, the rest."""
    from torch.profiler import ProfilerActivity, profile

    with profile(activities=[ProfilerActivity.CPU]) as prof:
        for batch in batches:
            step(batch)
    kinds = {"GEMM": ("aten::mm", "aten::addmm", "aten::bmm"), "oneDNN LSTM": ("aten::mkldnn_rnn_layer",)}
    shares = dict.fromkeys([*kinds, "other ops"], 0.0)
    for event in prof.key_averages():
        kind = next((k for k, names in kinds.items() if event.key.startswith(names)), "other ops")
        shares[kind] += event.self_cpu_time_total
    total = sum(shares.values())
    return ", ".join(f"{kind} {100 * t / total:.0f} %" for kind, t in shares.items() if t)


def one_update_s(policy: nn.Module, batch: dict, dtype: torch.dtype | None, reps: int = 5) -> float:
    """Median seconds of forward + backward + Adam step on ``batch`` under ``dtype`` autocast (None: off)."""
    # ``forward`` without its ``recurrent_autocast`` wrapper: no float32 fallback where the probe fails
    forward = type(policy).forward.__wrapped__
    optimizer = torch.optim.Adam(policy.parameters(), lr=1e-4)
    times = []
    for _ in range(reps + 1):
        t0 = time.perf_counter()
        with torch.autocast("cpu", dtype=dtype or torch.float32, enabled=dtype is not None):
            loss, _ = forward(policy, batch)
        loss.backward()
        optimizer.step()
        optimizer.zero_grad()
        times.append(time.perf_counter() - t0)
    return statistics.median(times[1:])


def bench(name: str, root: Path, args) -> None:
    from lerobot.scripts.lerobot_train import update_policy
    from lerobot.utils.logging_utils import AverageMeter, MetricsTracker

    from lerobot_play.policies.common.precision import autocast_supported

    torch.manual_seed(0)
    cfg, dataset, policy, pre, optimizer, scheduler, accelerator, loader = build(
        name, root, args.batch_size, args.num_workers
    )
    mixed = cfg.accelerator.mixed_precision
    run_dtype = torch.float32  # what the update runs in: the config's autocast, or the policies' fallback
    if mixed in DTYPES and autocast_supported("cpu", str(DTYPES[mixed]).removeprefix("torch.")):
        run_dtype = DTYPES[mixed]
    pc = cfg.policy
    print(
        f"\n[{name}] {dataset.num_frames} frames, {dataset.num_episodes} episodes; decoder {pc.decoder_type} "
        f"{pc.decoder_num_layers}x{pc.decoder_hidden_size}, {pc.action_head} head, {pc.state_encoding} states, "
        f"goal_relabelling={pc.goal_relabelling}, windows {pc.window_min_length}-{pc.window_max_length}, batch "
        f"{cfg.batch_size}, num_workers {cfg.num_workers}; mixed_precision={mixed} runs as {run_dtype}"
    )

    plain = copy.deepcopy(policy)  # unprepared: no Accelerate autocast wrapper (FLOPs, dtype check)
    memory_policy = copy.deepcopy(policy)
    memory_optimizer = type(optimizer)(memory_policy.parameters(), **optimizer.defaults)
    policy, optimizer, loader = accelerator.prepare(policy, optimizer, loader)
    memory_policy, memory_optimizer = accelerator.prepare(memory_policy, memory_optimizer)

    per_round = max(1, args.steps // args.rounds)
    batches = (batch for _ in itertools.count() for batch in loader)  # epoch after epoch
    first = next(batches)
    rest = (next(batches) for _ in range(per_round * args.rounds + WARMUP_STEPS - 1))
    held = [windows_in_ram(plain, b) for b in (first, *rest)]
    timed = held[WARMUP_STEPS:]
    mean_t = statistics.fmean(b["action_is_pad"].shape[1] for b in timed)
    mm_shape = (round(cfg.batch_size * mean_t), pc.decoder_hidden_size, pc.decoder_hidden_size)
    meters = {k: AverageMeter(k, ":.3f") for k in ("loss", "grad_norm", "lr", "update_s", "dataloading_s")}

    def step(p, batch, opt):
        tracker = MetricsTracker(cfg.batch_size, dataset.num_frames, dataset.num_episodes, meters)
        update_policy(tracker, p, batch, opt, cfg.optimizer.grad_clip_norm, accelerator, scheduler)

    for i in range(WARMUP_STEPS):
        step(policy, pre(next(batches)), optimizer)
        step(memory_policy, held[i], memory_optimizer)
    real_s = memory_s = loader_s = 0.0
    roofs = []
    for r in range(args.rounds):
        t0 = time.perf_counter()
        for _ in range(per_round):
            step(policy, pre(next(batches)), optimizer)
        real_s += time.perf_counter() - t0
        t0 = time.perf_counter()
        for i in range(per_round):
            step(memory_policy, timed[r * per_round + i], memory_optimizer)
        memory_s += time.perf_counter() - t0
        t0 = time.perf_counter()
        for _ in range(per_round):
            next(batches)
        loader_s += time.perf_counter() - t0
        roofs.append(mm_flops_per_s(*mm_shape, run_dtype))
    roof = statistics.median(roofs)
    steps = per_round * args.rounds
    take_s, prep_s, gather_s = main_process_costs(plain, pre, batches, loader_s / steps)
    shares = time_shares(lambda b: step(memory_policy, b, memory_optimizer), timed[:5])

    flops, counter = (
        statistics.fmean(c) for c in zip(*(counted_flops(plain, b) for b in timed), strict=True)
    )
    pad = 1.0 - statistics.fmean(float((~b["action_is_pad"]).float().mean()) for b in timed)
    real_sps, memory_sps = steps * cfg.batch_size / real_s, steps * cfg.batch_size / memory_s
    for label, sps, seconds in (("real (lerobot-train data path)", real_sps, real_s),
                                ("in-memory windows", memory_sps, memory_s)):  # fmt: skip
        print(f"{label + ':':32s}{sps:8.1f} samples/s, {seconds / steps * 1e3:6.2f} ms/update")
    print(f"{'of which the DataLoader alone:':32s}{loader_s / steps * 1e3:24.2f} ms/batch")
    memory_step = memory_s / steps
    outside = take_s + prep_s + gather_s
    tensors = sum(isinstance(v, torch.Tensor) for v in first.values())
    print(
        f"main process per batch besides the update: taking a ready batch {take_s * 1e3:.2f} ms "
        f"({cfg.num_workers} workers, {tensors} tensors per batch), preprocessor {prep_s * 1e3:.2f} ms, "
        f"window gather {gather_s * 1e3:.2f} ms: goal_loader_bound={memory_step / (memory_step + outside):.3f}"
    )
    print(
        f"counted FLOPs per update (analytic, forward + backward): {flops / 1e6:.1f} M "
        f"(FlopCounterMode: {counter / 1e6:.1f} M, no oneDNN LSTM); mean window T {mean_t:.1f}, "
        f"{100 * pad:.1f} % padded slots"
    )
    gflops = {
        "real": flops * real_sps / cfg.batch_size / 1e9,
        "memory": flops * memory_sps / cfg.batch_size / 1e9,
    }
    print(
        f"matmul roofline ({run_dtype}, {torch.get_num_threads()} threads): mm {'x'.join(map(str, mm_shape))} "
        f"{roof / 1e9:.1f} GFLOP/s (median of {len(roofs)} rounds, {min(roofs) / 1e9:.1f}-{max(roofs) / 1e9:.1f}); "
        f"model {gflops['real']:.2f} GFLOP/s real, {gflops['memory']:.2f} in-memory "
        f"(utilization in memory {gflops['memory'] * 1e9 / roof:.3f})"
    )
    print(f"in-memory update time (profiler, self CPU): {shares}")

    f32 = one_update_s(copy.deepcopy(plain), timed[0], None)
    try:
        bf16 = f"{one_update_s(copy.deepcopy(plain), timed[0], torch.bfloat16) * 1e3:.2f} ms"
    except RuntimeError as err:  # oneDNN has no bf16 LSTM on AVX2
        bf16 = f"fails ({str(err).splitlines()[0][:60]})"
    bf16_mm = mm_flops_per_s(*mm_shape, torch.bfloat16)
    print(
        f"one update: float32 {f32 * 1e3:.2f} ms, forced bf16 autocast {bf16}; the mm in bf16 "
        f"{bf16_mm / 1e9:.2f} GFLOP/s; oneDNN bf16 fast path: {torch.ops.mkldnn._is_mkldnn_bf16_supported()} "
        f"(CPU capability {torch.backends.cpu.get_cpu_capability()}); the config's bf16 runs as {run_dtype}"
    )
    print(f"{name}: goal_loader_efficiency={real_sps / memory_sps:.3f}")
    print(f"{name}: goal_train_flop_utilization={gflops['real'] * 1e9 / roof:.3f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--minutes", type=float, default=10.0, help="scripted play to record (min)")
    parser.add_argument("--steps", type=int, default=30, help="timed updates per path")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (steps split among them)")
    parser.add_argument("--batch_size", type=int, default=64)
    parser.add_argument("--policies", default="gcbc,lmp")
    parser.add_argument("--num_workers", type=int, default=None, help="default: the config file's (0)")
    parser.add_argument("--threads", type=int, default=None, help="torch threads (default: torch's)")
    parser.add_argument("--root", type=Path, default=None, help="reuse/keep the recorded play here")
    args = parser.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)

    root = args.root or Path(tempfile.mkdtemp(prefix="goal_bench_")) / "play"
    if not (root / "meta" / "info.json").exists():
        t0 = time.perf_counter()
        record(root, args.minutes)
        print(f"recorded {args.minutes:g} min of scripted play to {root} in {time.perf_counter() - t0:.1f} s")
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads, load {os.getloadavg()[0]:.2f}")
    for name in args.policies.split(","):
        bench(name, root, args)


if __name__ == "__main__":
    main()
