"""Can a decoder architecture learn the actions of a play dataset from ``(s_t, s_g)`` at a CPU budget?

Trains, outside the policy classes and on identical data, one of three networks with the project's
mixture-of-discretized-logistics head (10 components, 256 bins, all 8 action dims, actions min-max
normalized as the policies do) and reports the held-out correlation of the mixture mean with the recorded
position actions (x, y, z) every 250 steps:

- ``mlp``: a two-layer ReLU MLP (256 units) of one frame's ``[s_t, s_g]``, batches of 256 frames;
- ``lstm``: the GCBC decoder's 2 x 128 LSTM over hindsight windows (32-64 steps, 64 windows a batch,
  goal = the window's last state);
- ``lstm_skip``: the same LSTM with ``input_skip_size=256`` (the head also reads a two-layer MLP of the
  step's input; :mod:`lerobot_play.policies.common.input_skip`).

The ``mlp`` goal is the state 1-63 frames later in the same episode (what a hindsight window's end is).
Inputs are z-scored and clipped at 10 like the policies' normalized inputs. Episodes are split 90/10 into
train and held out (seed 0). Adam, no gradient clipping by default.

    python experiments/diagnostics/decoder_probe.py DATASET_ROOT --model lstm --steps 1500 --lr 1e-3
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch
from torch import nn

from lerobot_play.datasets.labeling import load_play_arrays
from lerobot_play.policies.common.discretized_logistic import DiscretizedLogisticHead
from lerobot_play.policies.common.input_skip import InputSkip

WINDOW = (32, 64)
MAX_AHEAD = 63


class Probe(nn.Module):
    """One of the three networks; ``forward`` maps (B, [T,] 38) inputs to a mixture over 8 actions."""

    def __init__(self, model: str) -> None:
        super().__init__()
        self.model = model
        if model == "mlp":
            self.body = nn.Sequential(nn.Linear(38, 256), nn.ReLU(), nn.Linear(256, 256), nn.ReLU())
            width = 256
        else:
            self.body = nn.LSTM(38, 128, num_layers=2, batch_first=True)
            self.skip = InputSkip(38, 256) if model == "lstm_skip" else None
            width = 128 + (256 if self.skip is not None else 0)
        self.head = DiscretizedLogisticHead(width, 8, 10)

    def forward(self, x: torch.Tensor):
        if self.model == "mlp":
            return self.head(self.body(x))
        h, _ = self.body(x)
        return self.head(h if self.skip is None else torch.cat([h, self.skip(x)], dim=-1))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root")
    parser.add_argument("--model", choices=("mlp", "lstm", "lstm_skip"), default="lstm")
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--lr", type=float, default=1e-3)
    parser.add_argument("--clip", type=float, default=None, help="gradient-norm clip (default: none)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    rng = np.random.default_rng(0)

    arrays = load_play_arrays(args.root)
    s, a, ep = arrays["states"], arrays["actions"], arrays["episode_index"]
    s = np.clip((s - s.mean(0)) / (s.std(0) + 1e-6), -10, 10).astype(np.float32)
    lo, hi = a.min(0), a.max(0)
    y = (2 * (a - lo) / np.maximum(hi - lo, 1e-8) - 1).astype(np.float32)
    bounds = {
        e: (int(np.flatnonzero(ep == e)[0]), int(np.flatnonzero(ep == e)[-1]) + 1) for e in np.unique(ep)
    }
    episodes = np.array(sorted(bounds))
    held_out = set(rng.choice(episodes, max(1, len(episodes) // 10), replace=False).tolist())
    pools = {"train": [e for e in episodes if e not in held_out], "held-out": sorted(held_out)}

    def frames(pool, n=256):
        """(n, 38) frames [s_t, s_{t+k}], k in 1..63 within the episode, and their (n, 8) actions."""
        rows, goals = [], []
        for e in rng.choice(pool, n):
            lo_, hi_ = bounds[e]
            t = int(rng.integers(lo_, hi_))
            rows.append(t)
            goals.append(min(t + int(rng.integers(1, MAX_AHEAD + 1)), hi_ - 1))
        x = np.concatenate([s[rows], s[goals]], axis=1)
        return torch.from_numpy(x), torch.from_numpy(y[rows]), torch.ones(n)

    def windows(pool, n=64):
        """(n, L, 38) windows with the window's last state as goal, (n, L, 8) actions, (n, L) mask."""
        length = int(rng.integers(WINDOW[0], WINDOW[1] + 1))
        x = np.zeros((n, length, 38), np.float32)
        t_ = np.zeros((n, length, 8), np.float32)
        m = np.zeros((n, length), np.float32)
        for i, e in enumerate(rng.choice(pool, n)):
            lo_, hi_ = bounds[e]
            start = int(rng.integers(lo_, hi_ - 1))
            stop = min(start + length, hi_)
            k = stop - start
            x[i, :k] = np.concatenate([s[start:stop], np.repeat(s[stop - 1][None], k, 0)], axis=1)
            t_[i, :k], m[i, :k] = y[start:stop], 1.0
        return torch.from_numpy(x), torch.from_numpy(t_), torch.from_numpy(m)

    draw = frames if args.model == "mlp" else windows
    fixed = {name: [draw(pool) for _ in range(8)] for name, pool in pools.items()}
    net = Probe(args.model)
    opt = torch.optim.Adam(net.parameters(), args.lr)

    def correlation(batches) -> np.ndarray:
        with torch.no_grad():
            pred, true = [], []
            for x, t_, m in batches:
                keep = m > 0
                pred.append(net(x).mean()[..., :3][keep])
                true.append(t_[..., :3][keep])
            p, q = torch.cat(pred).numpy(), torch.cat(true).numpy()
        return np.array([np.corrcoef(p[:, d], q[:, d])[0, 1] for d in range(3)])

    start_time = time.time()
    print(f"{args.model}: {len(pools['train'])} train / {len(held_out)} held-out episodes of {args.root}")
    for step in range(args.steps + 1):
        x, t_, m = draw(pools["train"])
        nll = -(net(x).log_prob(t_).sum(-1) * m).sum() / m.sum()
        opt.zero_grad()
        nll.backward()
        if args.clip is not None:
            nn.utils.clip_grad_norm_(net.parameters(), args.clip)
        opt.step()
        if step % 250 == 0:
            tr, ho = correlation(fixed["train"]), correlation(fixed["held-out"])
            print(
                f"step {step:5d}  nll/step {nll.item():6.2f}  corr x/y/z train {np.round(tr, 2)} "
                f"held-out {np.round(ho, 2)}  {time.time() - start_time:.0f} s",
                flush=True,
            )


if __name__ == "__main__":
    main()
