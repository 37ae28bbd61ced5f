"""Does a decoder learn the arm's motion? A short teacher-forced training probe on a play dataset.

Trains the project's own recurrent core and mixture head (``RecurrentCore``, ``DiscretizedLogisticHead``,
``StateDelta``: the modules the policies use) on hindsight-relabelled 32-64-step windows of a play dataset,
goal = the window's last state (GCBC's input), batch 64, Adam, for ``--steps`` steps, and every 100 steps
prints on 256 windows of two held-out episodes: the NLL per action dimension and, for the three position
dimensions, the correlation of the predicted mixture mean with the recorded action and the ratio of their
standard deviations. Also printed once: the held-out R^2 of linear least-squares fits of the normalized
actions on ``s_t`` and on ``(s_t, s_t - s_{t-1})``.

    python experiments/diagnostics/motion_probe.py DATASET_ROOT [--state-delta] [--lr 1e-3] [--clip 1]

Without ``--state-delta`` this is GCBC's decoder as the paper builds it; with it, the ``state_delta_input``
variant (delta into the core and, skipped, into the head; ``--no-head-skip``: into the core only). One
thread, seed 0 unless ``--seed``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from lerobot_play.policies.common.discretized_logistic import DiscretizedLogisticHead
from lerobot_play.policies.common.recurrent import RecurrentCore
from lerobot_play.policies.common.state_delta import StateDelta
from lerobot_play.policies.common.windows import FrameTable

KEYS = {"observation.state": 8, "observation.environment_state": 11, "action": 8}
HELD_OUT = 2  # the last two episodes


class _Meta:
    """The few ``LeRobotDatasetMetadata`` fields ``FrameTable.from_dataset_meta`` reads."""

    def __init__(self, root: str) -> None:
        from lerobot.datasets import LeRobotDatasetMetadata

        meta = LeRobotDatasetMetadata("local/probe", root=root)
        self.root, self.data_path, self.episodes, self.features = (
            meta.root,
            meta.data_path,
            meta.episodes,
            meta.features,
        )


def _linear_r2(x: np.ndarray, y: np.ndarray, train: np.ndarray) -> np.ndarray:
    design = np.concatenate([x, np.ones((len(x), 1))], axis=1)
    weights, *_ = np.linalg.lstsq(design[train], y[train], rcond=None)
    residual = y[~train] - design[~train] @ weights
    return 1.0 - residual.var(0) / y[~train].var(0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root")
    parser.add_argument("--steps", type=int, default=600)
    parser.add_argument("--lr", type=float, default=2e-4)
    parser.add_argument("--clip", type=float, default=10.0)
    parser.add_argument("--hidden", type=int, default=128)
    parser.add_argument("--state-delta", action="store_true")
    parser.add_argument(
        "--no-head-skip", action="store_true", help="with --state-delta: delta into the LSTM only"
    )
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)

    table = FrameTable.from_dataset_meta(_Meta(args.root), KEYS)
    raw = {k: v.clone() for k, v in table.columns.items()}
    states = torch.cat([raw["observation.state"], raw["observation.environment_state"]], dim=-1)
    mean, std = states.mean(0), states.std(0).clamp_min(1e-8)
    low, high = raw["action"].min(0).values, raw["action"].max(0).values
    x = (states - mean) / std  # (N, 19) normalized like MEAN_STD
    a = (raw["action"] - low) / (high - low).clamp_min(1e-8) * 2 - 1  # (N, 8) like MIN_MAX
    n = table.num_frames
    ends = torch.unique(table.episode_end)
    test_from = int(ends[-HELD_OUT - 1]) - table.first_index
    train = np.arange(n) < test_from

    prev = x[table.previous_rows(torch.arange(n))]
    r2_s = _linear_r2(x.numpy(), a[:, :3].numpy(), train)
    r2_sd = _linear_r2(torch.cat([x, x - prev], 1).numpy(), a[:, :3].numpy(), train)
    print(
        f"held-out linear R^2 of the position actions: on s_t {np.round(r2_s, 2)}, on (s_t, ds_t) {np.round(r2_sd, 2)}"
    )

    delta = StateDelta(19, clip=10.0) if args.state_delta else None
    if delta is not None:
        same = table.episode_end[1:] == table.episode_end[:-1]  # (N - 1,)
        in_train = torch.arange(1, n) < test_from
        delta.fit((x[1:] - x[:-1])[same & in_train])
    extra = 19 if delta is not None else 0
    skip = extra if not args.no_head_skip else 0
    core = RecurrentCore(19 + 19 + extra, args.hidden, 2, "lstm")
    head = DiscretizedLogisticHead(args.hidden + skip, 8, 10)
    params = [*core.parameters(), *head.parameters()]
    optimizer = torch.optim.Adam(params, lr=args.lr)

    def windows(rows_from: int, rows_to: int, batch: int, seed: int):
        g = torch.Generator().manual_seed(seed)
        starts = torch.randint(rows_from, rows_to, (batch,), generator=g)
        win = table.windows(starts + table.first_index, 32, 64, g)
        rows = (starts.unsqueeze(1) + torch.arange(win.is_pad.shape[1])).clamp_max(
            (starts + win.lengths - 1).unsqueeze(1)
        )
        return rows, win.is_pad, starts + win.lengths - 1, table.previous_rows(starts)

    def loss(rows, is_pad, last, prev_rows, report=False):
        s = x[rows]  # (B, T, 19)
        inputs = [s, x[last].unsqueeze(1).expand_as(s)]
        d = None if delta is None else delta.window(s, x[prev_rows])
        features, _ = core(torch.cat(inputs if d is None else [*inputs, d], dim=-1))
        dist = head(features if d is None or not skip else torch.cat([features, d], dim=-1))
        valid = (~is_pad).float()
        per_dim = (-dist.log_prob(a[rows]) * valid.unsqueeze(-1)).sum((0, 1)) / valid.sum()
        if report:
            pred, true = dist.mean()[:, 8:, :3].reshape(-1, 3), a[rows][:, 8:, :3].reshape(-1, 3)
            corr = [float(np.corrcoef(pred[:, j], true[:, j])[0, 1]) for j in range(3)]
            ratio = (pred.std(0) / true.std(0)).numpy()
            return per_dim, np.round(corr, 2), np.round(ratio, 2)
        return per_dim

    test = windows(test_from, n - 32, 256, 12345)
    start = time.time()
    for step in range(1, args.steps + 1):
        per_dim = loss(*windows(0, test_from - 32, 64, step + 1000 * args.seed))
        optimizer.zero_grad()
        per_dim.sum().backward()
        torch.nn.utils.clip_grad_norm_(params, args.clip)
        optimizer.step()
        if step % 100 == 0:
            with torch.no_grad():
                held, corr, ratio = loss(*test, report=True)
            print(
                f"step {step:5d}  held-out nll {held.sum():.2f} (per dim {np.round(held.numpy(), 2)})  "
                f"position corr {corr} std ratio {ratio}  {time.time() - start:.0f} s",
                flush=True,
            )


if __name__ == "__main__":
    main()
