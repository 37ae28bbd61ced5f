"""Play-BC training throughput: the lerobot-train data path vs the same windows already in memory.

Writes a synthetic play dataset (default 30 min at 30 Hz of smooth random-walk play, as real
``LeRobotDataset`` files), then trains the CPU-size Play-BC (``configs/train_play_bc_cpu.json``: 2 x 256
LSTM, bf16 autocast) two ways, interleaved in rounds so machine noise hits both alike:

- **real**: what ``lerobot-train`` runs: ``make_dataset`` from a ``TrainPipelineConfig``,
  ``EpisodeAwareSampler`` + ``DataLoader``, the preprocessor, the policy's RAM window gather, and
  ``lerobot_train.update_policy`` (Accelerate autocast, backward, grad clip, Adam step);
- **in-memory**: the same model and ``update_policy`` on (B, T, D) windows gathered beforehand and held
  as tensors (no loader, no preprocessor, no gather).

Prints samples/s for both and ends with ``loader_efficiency=<real / in-memory>``.

Usage: ``.venv/bin/python benchmarks/train_throughput.py [--minutes=30] [--steps=30] [--num_workers=N]``
"""

from __future__ import annotations

import argparse
import copy
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("HF_HUB_DISABLE_TELEMETRY", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402

CONFIG_FILE = Path(__file__).resolve().parents[1] / "configs" / "train_play_bc_cpu.json"
EPISODE_S = 60  # one-minute episodes, like cloned play (s)
WARMUP_STEPS = 3


def write_dataset(root: Path, minutes: float, seed: int = 0) -> None:
    """Smooth random-walk play: ``minutes`` of 30 Hz frames in one-minute episodes."""
    from lerobot.datasets import LeRobotDataset

    from lerobot_play.datasets.features import ACTION_HIGH, FPS, dataset_features

    rng = np.random.default_rng(seed)
    ds = LeRobotDataset.create("local/bench_play", FPS, dataset_features(), root=root, use_videos=False)
    frames_per_episode = EPISODE_S * FPS
    for _ in range(max(1, round(minutes * 60 / EPISODE_S))):
        velocity = np.cumsum(rng.normal(0.0, 0.1, (frames_per_episode, 8)), axis=0)
        action = (np.tanh(velocity / 3.0) * ACTION_HIGH).astype(np.float32)  # smooth, within bounds
        state = np.cumsum(rng.normal(0.0, 0.01, (frames_per_episode, 19)), axis=0).astype(np.float32)
        for t in range(frames_per_episode):
            ds.add_frame(
                {
                    "observation.state": state[t, :8],
                    "observation.environment_state": state[t, 8:],
                    "action": action[t],
                    "source": "human",
                    "task": "play",
                }
            )
        ds.save_episode()
    ds.finalize()


def build(root: Path, num_workers: int | None, batch_size: int):
    """Dataset, policy, processors, loader, optimizer and accelerator, as lerobot-train builds them."""
    from accelerate import Accelerator
    from lerobot.configs.train import TrainPipelineConfig
    from lerobot.datasets import EpisodeAwareSampler
    from lerobot.datasets.factory import make_dataset
    from lerobot.optim.factory import make_optimizer_and_scheduler
    from lerobot.policies.factory import make_policy, make_pre_post_processors

    import lerobot_play  # noqa: F401  (registers play_bc)

    cli_args = [
        "--dataset.repo_id=local/bench_play",
        f"--dataset.root={root}",
        "--dataset.video_backend=pyav",
        f"--batch_size={batch_size}",
    ]
    if num_workers is not None:
        cli_args.append(f"--num_workers={num_workers}")
    # exactly what `lerobot-train --config_path=configs/train_play_bc_cpu.json <cli_args>` parses
    cfg = TrainPipelineConfig.from_pretrained(str(CONFIG_FILE), cli_args=cli_args)
    cfg.validate()
    dataset = make_dataset(cfg)
    policy = make_policy(cfg.policy, ds_meta=dataset.meta)
    pre, _ = make_pre_post_processors(cfg.policy, dataset_stats=dataset.meta.stats)
    optimizer, scheduler = make_optimizer_and_scheduler(cfg, policy)
    mixed = cfg.accelerator.mixed_precision
    accelerator = Accelerator(cpu=True, mixed_precision=mixed, step_scheduler_with_optimizer=False)
    sampler = EpisodeAwareSampler(
        dataset.meta.episodes["dataset_from_index"],
        dataset.meta.episodes["dataset_to_index"],
        episode_indices_to_use=dataset.episodes,
        drop_n_last_frames=cfg.policy.drop_n_last_frames,
        shuffle=True,
        seed=0,
        absolute_to_relative_idx=dataset.absolute_to_relative_idx,
    )
    loader = torch.utils.data.DataLoader(
        dataset,
        batch_size=cfg.batch_size,
        sampler=sampler,
        pin_memory=False,
        drop_last=False,
        **_worker_kwargs(cfg),
    )
    return cfg, dataset, policy, pre, optimizer, scheduler, accelerator, loader


def windows_in_ram(table, policy_cfg, batch: dict) -> dict:
    """The (B, T, D) windows Play-BC's ``forward`` cuts for a loader batch, as a windowed batch."""
    if table is None:
        raise RuntimeError("the policy was built without dataset_meta: no training windows in RAM")
    win = table.windows(batch["index"], policy_cfg.window_min_length, policy_cfg.window_max_length)
    return {**win.values, "action_is_pad": win.is_pad}


def _worker_kwargs(cfg) -> dict:
    """lerobot-train's own DataLoader worker settings (LeRobot 0.7 ``lerobot_train.train``)."""
    workers = cfg.num_workers > 0
    return {
        "num_workers": cfg.num_workers,
        "prefetch_factor": cfg.prefetch_factor if workers else None,
        "persistent_workers": cfg.persistent_workers and workers,
        "multiprocessing_context": cfg.dataloader_multiprocessing_context if workers else None,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--minutes", type=float, default=30.0, help="synthetic play to write (min)")
    parser.add_argument("--steps", type=int, default=30, help="timed steps per path")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (steps split among them)")
    parser.add_argument("--batch_size", type=int, default=64)
    parser.add_argument("--num_workers", type=int, default=None, help="default: the config file's (2)")
    parser.add_argument("--root", type=Path, default=None, help="reuse/keep the dataset here")
    args = parser.parse_args()

    from lerobot.configs.types import FeatureType  # noqa: F401  (import lerobot before timing)
    from lerobot.scripts.lerobot_train import update_policy
    from lerobot.utils.logging_utils import AverageMeter, MetricsTracker

    root = args.root or Path(tempfile.mkdtemp(prefix="play_bc_bench_")) / "ds"
    if not (root / "meta" / "info.json").exists():
        t0 = time.perf_counter()
        write_dataset(root, args.minutes)
        print(f"wrote {root} in {time.perf_counter() - t0:.1f} s")
    torch.manual_seed(0)
    cfg, dataset, policy, pre, optimizer, scheduler, accelerator, loader = build(
        root, args.num_workers, args.batch_size
    )
    print(
        f"dataset: {dataset.num_frames} frames, {dataset.num_episodes} episodes; policy {cfg.policy.rnn_type} "
        f"{cfg.policy.decoder_num_layers}x{cfg.policy.decoder_hidden_size}, mixed precision {cfg.accelerator.mixed_precision}, batch "
        f"{cfg.batch_size}, windows {cfg.policy.window_min_length}-{cfg.policy.window_max_length}, "
        f"num_workers {cfg.num_workers}, torch threads {torch.get_num_threads()}"
    )

    memory_policy = copy.deepcopy(policy)
    memory_optimizer = type(optimizer)(memory_policy.parameters(), **optimizer.defaults)
    policy, optimizer, loader = accelerator.prepare(policy, optimizer, loader)
    memory_policy, memory_optimizer = accelerator.prepare(memory_policy, memory_optimizer)

    # The in-memory windows: gathered once from the same loader's batches, held as tensors.
    per_round = max(1, args.steps // args.rounds)
    n_batches = per_round * args.rounds + WARMUP_STEPS
    table = accelerator.unwrap_model(policy).frame_table
    held, it = [], iter(loader)
    for _ in range(n_batches):
        held.append(windows_in_ram(table, cfg.policy, next(it)))
    meters = {k: AverageMeter(k, ":.3f") for k in ("loss", "grad_norm", "lr", "update_s", "dataloading_s")}

    def tracker():
        return MetricsTracker(cfg.batch_size, dataset.num_frames, dataset.num_episodes, meters)

    def real_step(dl_iter):
        batch = pre(next(dl_iter))
        update_policy(tracker(), policy, batch, optimizer, cfg.optimizer.grad_clip_norm, accelerator)

    def memory_step(i):
        update_policy(
            tracker(), memory_policy, held[i], memory_optimizer, cfg.optimizer.grad_clip_norm, accelerator
        )

    dl_iter = iter(loader)
    for i in range(WARMUP_STEPS):
        real_step(dl_iter)
        memory_step(i)
    real_s = memory_s = 0.0
    for r in range(args.rounds):
        t0 = time.perf_counter()
        for _ in range(per_round):
            real_step(dl_iter)
        real_s += time.perf_counter() - t0
        t0 = time.perf_counter()
        for i in range(per_round):
            memory_step(WARMUP_STEPS + r * per_round + i)
        memory_s += time.perf_counter() - t0
    n = per_round * args.rounds * cfg.batch_size
    real_sps, memory_sps = n / real_s, n / memory_s
    print(
        f"real (lerobot-train data path): {real_sps:.1f} samples/s, {real_s / (n / cfg.batch_size):.4f} s/step"
    )
    print(
        f"in-memory windows:              {memory_sps:.1f} samples/s, {memory_s / (n / cfg.batch_size):.4f} s/step"
    )
    print(f"loader_efficiency={real_sps / memory_sps:.3f}")


if __name__ == "__main__":
    main()
