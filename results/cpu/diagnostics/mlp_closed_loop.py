"""A per-step MLP goal-conditioned BC policy, trained in minutes and rolled out on the held-out suite.

A reference point for GCBC and LMP that is free of their recurrent decoders and windows: a two-layer ReLU MLP
of ``(s_t, s_t - s_{t-1}, s_g)`` (19-D each, z-scored) predicts the 8-D action ``a_t``, trained on every
frame of a play dataset with Adam (lr 1e-3, batch 256). It asks two questions the policies' own numbers
cannot separate: how much does the *goal choice* matter, and is the *policy class* what limits success?

- ``--goal=last``: the goal is the episode's last state (only meaningful for task demonstrations, such as
  ``solver_demos.py``'s, which end at the task's success);
- ``--goal=hindsight``: the state ``k ~ U[1, horizon]`` steps later in the same episode (capped at its end),
  drawn once per frame: the horizon GCBC and LMP train with (``horizon=63``: their 32-64-step windows);
- ``--goal=window``: GCBC's relabelling itself. Each batch is ``--batch_windows`` windows of 32-64
  consecutive frames (cut at episode ends), and every frame of a window has the window's last frame as its
  goal: one goal per ~48 frames, as in GCBC's batches, instead of one per frame.

``--head=mse`` regresses the z-scored action; ``--head=logistic`` uses the policies' own head (a mixture of
10 discretized logistics over 256 bins per dimension, trained by exact NLL) and acts with its mean. The
rollout is :mod:`suite_rollout`'s: for each of the 18 tasks, the first ``--instances`` held-out suite
instances, instance start, the instance's 19-D goal, 240 steps, success at the task's predicate. Printed:
the training loss every 2,000 steps, then the success count per task and in all.

    python results/cpu/diagnostics/mlp_closed_loop.py DATASET_DIR [--goal=hindsight] [--horizon=63]
        [--head=mse] [--steps=20000] [--instances=5] [--seed=0]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import torch
from suite_rollout import rollout
from torch import nn

from lerobot_play.datasets import features as F  # noqa: N812
from lerobot_play.datasets.labeling import load_play_arrays
from lerobot_play.envs.playroom.suite import load_suite
from lerobot_play.envs.playroom.tasks import TASK_NAMES
from lerobot_play.policies.common.discretized_logistic import DiscretizedLogisticHead

HIDDEN, BATCH, LR = 256, 256, 1e-3
FULL = F.FULL_STATE_DIM
ACT_LOW, ACT_HIGH = F.ACTION_LOW.astype(np.float64), F.ACTION_HIGH.astype(np.float64)


def training_arrays(
    root: Path, goal: str, horizon: int, seed: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Inputs (N, 57) = (s_t, s_t - s_{t-1}, s_g), actions (N, 8) and each frame's episode's last row (N,).

    For ``goal="window"`` the goal columns hold a per-frame hindsight draw: they only set the input scaling;
    :class:`WindowSampler` puts the window goals in at training time.
    """
    arrays = load_play_arrays(root)
    states, actions, episode = arrays["states"], arrays["actions"], arrays["episode_index"]
    first = np.r_[True, episode[1:] != episode[:-1]]
    if len(np.unique(episode)) != first.sum():
        raise ValueError(f"{root}: expected each episode's frames to be contiguous")
    starts = np.flatnonzero(first)
    ends = np.r_[starts[1:], len(states)] - 1
    last = np.repeat(ends, np.diff(np.r_[starts, len(states)]))  # each frame's episode's last row
    if goal == "last":
        goal_rows = last
    else:
        ahead = np.random.default_rng(seed).integers(1, horizon + 1, len(states))
        goal_rows = np.minimum(np.arange(len(states)) + ahead, last)
    delta = np.zeros_like(states)
    delta[~first] = (states[1:] - states[:-1])[~first[1:]]
    return np.concatenate([states, delta, states[goal_rows]], axis=1), actions, last


class WindowSampler:
    """Batches of whole windows, GCBC's way: ``windows`` starts drawn uniformly over all frames, lengths
    ``U[32, 64]`` cut at the episode's last frame; every frame's goal is its window's last frame."""

    def __init__(self, last: np.ndarray, windows: int, seed: int) -> None:
        self.last, self.windows = torch.as_tensor(last), windows
        self.generator = torch.Generator().manual_seed(seed)

    def sample(self) -> tuple[torch.Tensor, torch.Tensor]:
        """(frame rows, goal rows) of one batch."""
        starts = torch.randint(0, len(self.last), (self.windows,), generator=self.generator)
        lengths = torch.randint(32, 65, (self.windows,), generator=self.generator)
        ends = torch.minimum(starts + lengths - 1, self.last[starts])
        rows = [torch.arange(int(a), int(b) + 1) for a, b in zip(starts, ends, strict=True)]
        goals = [torch.full((len(r),), int(b)) for r, b in zip(rows, ends, strict=True)]
        return torch.cat(rows), torch.cat(goals)


class MLPPolicy:
    """The MLP, its input and output scalings, and one step of acting on env observations."""

    def __init__(self, inputs: np.ndarray, actions: np.ndarray, head: str) -> None:
        self.head = head
        self.x_mean, self.x_std = inputs.mean(0), inputs.std(0) + 1e-6
        self.a_low, self.a_high = actions.min(0), np.maximum(actions.max(0), actions.min(0) + 1e-8)
        self.a_mean, self.a_std = actions.mean(0), actions.std(0) + 1e-8
        out = (
            nn.Linear(HIDDEN, F.ACTION_DIM)
            if head == "mse"
            else DiscretizedLogisticHead(HIDDEN, F.ACTION_DIM, 10)
        )
        self.net = nn.Sequential(
            nn.Linear(inputs.shape[1], HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, HIDDEN), nn.ReLU(), out
        )

    def targets(self, actions: np.ndarray) -> torch.Tensor:
        if self.head == "mse":
            return torch.tensor((actions - self.a_mean) / self.a_std, dtype=torch.float32)
        return torch.tensor(2 * (actions - self.a_low) / (self.a_high - self.a_low) - 1, dtype=torch.float32)

    def loss(self, x: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
        out = self.net(x)
        return ((out - y) ** 2).mean() if self.head == "mse" else -out.log_prob(y).sum(-1).mean()

    def scale(self, inputs: np.ndarray) -> torch.Tensor:
        return torch.tensor((inputs - self.x_mean) / self.x_std, dtype=torch.float32)

    @torch.no_grad()
    def action(self, inputs: np.ndarray) -> np.ndarray:
        out = self.net(self.scale(inputs)[None])
        if self.head == "mse":
            a = out[0].numpy() * self.a_std + self.a_mean
        else:
            a = (out.mean()[0].numpy() + 1) / 2 * (self.a_high - self.a_low) + self.a_low
        return np.clip(a, ACT_LOW, ACT_HIGH).astype(np.float32)


def train(
    policy: MLPPolicy,
    inputs: np.ndarray,
    actions: np.ndarray,
    steps: int,
    seed: int,
    windows: WindowSampler | None = None,
) -> None:
    """Adam on random batches: ``BATCH`` i.i.d. frames, or ``windows``' batches with their window goals."""
    torch.manual_seed(seed)
    x, y = policy.scale(inputs), policy.targets(actions)
    if windows is not None:  # every state, scaled as a goal
        goal_cols = slice(2 * FULL, 3 * FULL)
        scaled_states = torch.tensor(
            (inputs[:, :FULL] - policy.x_mean[goal_cols]) / policy.x_std[goal_cols], dtype=torch.float32
        )
    opt = torch.optim.Adam(policy.net.parameters(), LR)
    t0 = time.perf_counter()
    for step in range(1, steps + 1):
        if windows is None:
            idx = torch.randint(0, len(x), (BATCH,))
            batch = x[idx]
        else:
            idx, goal_idx = windows.sample()
            batch = torch.cat([x[idx, : 2 * FULL], scaled_states[goal_idx]], dim=1)
        loss = policy.loss(batch, y[idx])
        opt.zero_grad()
        loss.backward()
        opt.step()
        if step % 2000 == 0 or step == steps:
            print(f"step {step}: loss {loss.item():.4f} ({time.perf_counter() - t0:.0f} s)", flush=True)
    policy.net.eval()


def make_actor(policy: MLPPolicy):
    def make_step(first_obs: dict, goal: np.ndarray):
        previous = [None]

        def step(obs: dict) -> np.ndarray:
            s = np.concatenate([obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE]]).astype(np.float64)
            d = np.zeros_like(s) if previous[0] is None else s - previous[0]
            previous[0] = s
            return policy.action(np.concatenate([s, d, goal]))

        return step

    return make_step


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset", type=Path)
    parser.add_argument("--goal", choices=["last", "hindsight", "window"], default="hindsight")
    parser.add_argument("--batch_windows", type=int, default=5)
    parser.add_argument("--horizon", type=int, default=63)
    parser.add_argument("--head", choices=["mse", "logistic"], default="mse")
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--instances", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if args.horizon < 1:
        parser.error(f"--horizon: expected an integer >= 1, got {args.horizon}")
    if args.batch_windows < 1:
        parser.error(f"--batch_windows: expected an integer >= 1, got {args.batch_windows}")
    torch.set_num_threads(1)
    inputs, actions, last = training_arrays(args.dataset, args.goal, args.horizon, args.seed)
    print(f"{args.dataset}: {len(inputs)} frames, goal={args.goal} horizon={args.horizon} head={args.head}")
    policy = MLPPolicy(inputs, actions, args.head)
    windows = WindowSampler(last, args.batch_windows, args.seed) if args.goal == "window" else None
    train(policy, inputs, actions, args.steps, args.seed, windows)
    make_step = make_actor(policy)
    suite, cells, total = load_suite(), [], 0
    for task in TASK_NAMES:
        wins = 0
        for inst in suite[task][: args.instances]:
            run = rollout(
                task, inst, lambda obs, goal=inst.goal: make_step(obs, np.asarray(goal, np.float64))
            )
            wins += run.success_at is not None
        cells.append(f"{task}:{wins}")
        total += wins
    n = len(TASK_NAMES) * args.instances
    print(" ".join(cells))
    print(f"success={total}/{n} ({100 * total / n:.1f} %)")


if __name__ == "__main__":
    main()
