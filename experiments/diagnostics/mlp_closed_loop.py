"""A per-step MLP goal-conditioned BC policy, trained in minutes and rolled out on the held-out suite.

A reference point for GCBC and LMP that is free of their recurrent decoders and windows: a two-layer ReLU MLP
of ``(s_t, s_t - s_{t-1}, s_g)`` (19-D each, z-scored) predicts the 8-D action ``a_t``, trained on every
frame of a play dataset with Adam (lr 1e-3, batch 256). It asks two questions the policies' own numbers
cannot separate: how much does the *goal choice* matter, and is the *policy class* what limits success?

- ``--goal=last``: the goal is the episode's last state (only meaningful for task demonstrations, such as
  ``solver_demos.py``'s, which end at the task's success);
- ``--goal=hindsight``: the state ``k ~ U[1, horizon]`` steps later in the same episode (capped at its end),
  drawn once per frame: the horizon GCBC and LMP train with (``horizon=63``: their 32-64-step windows);
- ``--goal=event``: only frames that lead to a task event are trained on, each with the state where that
  event completes as its goal: frame ``t`` of a hindsight label (``labeling.hindsight_labels``: from ``start``
  the task holds at ``end``, at most 300 steps later) with ``start <= t < end`` gets the nearest such ``end``.
  The demonstrations' kind of example, cut out of play; not the paper's relabelling (diagnostic only);
- ``--goal_space=env``: the goal's 8 robot dims are zeroed in training and acting (the policies'
  ``goal_space="env"``: only the 11 environment dims say where to go; not with ``--goal=window``);
- ``--goal=window``: GCBC's relabelling itself. Each batch is ``--batch_windows`` windows of 32-64
  consecutive frames (cut at episode ends), and every frame of a window has the window's last frame as its
  goal: one goal per ~48 frames, as in GCBC's batches, instead of one per frame.

``--head=mse`` regresses the z-scored action; ``--head=gaussian`` fits a diagonal Gaussian of learned std to
it (NLL); ``--head=logistic`` uses the policies' own head (a mixture of ``--components`` discretized
logistics over 256 bins per dimension, trained by exact NLL) and acts with its mean (``--act=mode``: its
most probable bin). The rollout is :mod:`suite_rollout`'s: for each of the 18 tasks, the first
``--instances`` held-out suite instances, instance start, the instance's 19-D goal, 240 steps, success at
the task's predicate. Printed: the training loss every 2,000 steps, then the success count per task and in
all.

    python experiments/diagnostics/mlp_closed_loop.py DATASET_DIR [DATASET_DIR ...] [--goal=hindsight|last|window|event] [--horizon=63]
        [--goal_space=full|env] [--head=mse|gaussian|logistic] [--components=10] [--act=mean]
        [--steps=20000] [--instances=5] [--seed=0]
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
from lerobot_play.datasets.labeling import hindsight_labels, load_play_arrays
from lerobot_play.envs.playroom.suite import load_suite
from lerobot_play.envs.playroom.tasks import TASK_NAMES
from lerobot_play.policies.common.discretized_logistic import DiscretizedLogisticHead

HIDDEN, BATCH, LR = 256, 256, 1e-3
FULL = F.FULL_STATE_DIM
ACT_LOW, ACT_HIGH = F.ACTION_LOW.astype(np.float64), F.ACTION_HIGH.astype(np.float64)


def training_arrays(
    roots: Path | list[Path], goal: str, horizon: int, seed: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Inputs (N, 57) = (s_t, s_t - s_{t-1}, s_g), actions (N, 8) and each frame's episode's last row (N,).

    ``roots``: one dataset, or several whose frames are used together (their episodes kept apart). For
    ``goal="window"`` the goal columns hold a per-frame hindsight draw: they only set the input scaling;
    :class:`WindowSampler` puts the window goals in at training time.
    """
    roots = [roots] if isinstance(roots, Path) else list(roots)
    parts = [load_play_arrays(root) for root in roots]
    states = np.concatenate([a["states"] for a in parts])
    actions = np.concatenate([a["actions"] for a in parts])
    offsets = np.cumsum([0] + [int(a["episode_index"].max()) + 1 for a in parts[:-1]])
    episode = np.concatenate([a["episode_index"] + off for a, off in zip(parts, offsets, strict=True)])
    first = np.r_[True, episode[1:] != episode[:-1]]
    if len(np.unique(episode)) != first.sum():
        raise ValueError(f"{roots}: expected each episode's frames to be contiguous")
    starts = np.flatnonzero(first)
    ends = np.r_[starts[1:], len(states)] - 1
    last = np.repeat(ends, np.diff(np.r_[starts, len(states)]))  # each frame's episode's last row
    if goal == "last":
        goal_rows = last
    elif goal == "event":
        goal_rows = event_goal_rows(states, episode)
    else:
        ahead = np.random.default_rng(seed).integers(1, horizon + 1, len(states))
        goal_rows = np.minimum(np.arange(len(states)) + ahead, last)
    delta = np.zeros_like(states)
    delta[~first] = (states[1:] - states[:-1])[~first[1:]]
    keep = goal_rows >= 0  # --goal=event: only the frames that lead to an event
    inputs = np.concatenate([states, delta, states[np.maximum(goal_rows, 0)]], axis=1)
    return inputs[keep], actions[keep], last[keep]


def event_goal_rows(states: np.ndarray, episode: np.ndarray) -> np.ndarray:
    """Per frame, the row where the nearest task event it leads to completes (-1: it leads to none)."""
    rows = np.full(len(states), np.iinfo(np.int64).max)
    for label in hindsight_labels(states, episode):
        span = slice(label.start, label.end)
        rows[span] = np.minimum(rows[span], label.end)
    rows[rows == np.iinfo(np.int64).max] = -1
    return rows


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
    """The MLP, its input and output scalings, and one step of acting on env observations.

    Heads: ``mse`` (z-scored action, squared error), ``gaussian`` (z-scored action, a diagonal Gaussian of
    learned std, NLL), ``logistic`` (the policies' discretized-logistic mixture of ``components`` over the
    min-max scaled action, exact NLL). Acting uses the head's mean, or with ``act="mode"`` its mode.
    """

    def __init__(
        self, inputs: np.ndarray, actions: np.ndarray, head: str, components: int = 10, act: str = "mean"
    ) -> None:
        self.head, self.act = head, act
        self.x_mean, self.x_std = inputs.mean(0), inputs.std(0) + 1e-6
        self.a_low, self.a_high = actions.min(0), np.maximum(actions.max(0), actions.min(0) + 1e-8)
        self.a_mean, self.a_std = actions.mean(0), actions.std(0) + 1e-8
        if head == "logistic":
            out = DiscretizedLogisticHead(HIDDEN, F.ACTION_DIM, components)
        else:
            out = nn.Linear(HIDDEN, F.ACTION_DIM * (2 if head == "gaussian" else 1))
        self.net = nn.Sequential(
            nn.Linear(inputs.shape[1], HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, HIDDEN), nn.ReLU(), out
        )

    def targets(self, actions: np.ndarray) -> torch.Tensor:
        if self.head == "logistic":
            scaled = 2 * (actions - self.a_low) / (self.a_high - self.a_low) - 1
            return torch.tensor(scaled, dtype=torch.float32)
        return torch.tensor((actions - self.a_mean) / self.a_std, dtype=torch.float32)

    def loss(self, x: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
        out = self.net(x)
        if self.head == "mse":
            return ((out - y) ** 2).mean()
        if self.head == "gaussian":
            mean, log_std = out.chunk(2, dim=-1)
            log_std = log_std.clamp(-7.0, 2.0)
            return (0.5 * ((y - mean) * torch.exp(-log_std)) ** 2 + log_std).sum(-1).mean()
        return -out.log_prob(y).sum(-1).mean()

    def scale(self, inputs: np.ndarray) -> torch.Tensor:
        return torch.tensor((inputs - self.x_mean) / self.x_std, dtype=torch.float32)

    @torch.no_grad()
    def action(self, inputs: np.ndarray) -> np.ndarray:
        out = self.net(self.scale(inputs)[None])
        if self.head == "logistic":
            chosen = out.mode() if self.act == "mode" else out.mean()
            a = (chosen[0].numpy() + 1) / 2 * (self.a_high - self.a_low) + self.a_low
        else:  # the mean (= mode) of the regression or of the Gaussian
            a = out[0, : F.ACTION_DIM].numpy() * self.a_std + self.a_mean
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
    parser.add_argument("dataset", type=Path, nargs="+", help="one or more play datasets, used together")
    parser.add_argument("--goal", choices=["last", "hindsight", "window", "event"], default="hindsight")
    parser.add_argument("--batch_windows", type=int, default=5)
    parser.add_argument("--horizon", type=int, default=63)
    parser.add_argument("--head", choices=["mse", "gaussian", "logistic"], default="mse")
    parser.add_argument("--goal_space", choices=["full", "env"], default="full")
    parser.add_argument("--components", type=int, default=10)
    parser.add_argument("--act", choices=["mean", "mode"], default="mean")
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--instances", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if args.horizon < 1:
        parser.error(f"--horizon: expected an integer >= 1, got {args.horizon}")
    if args.goal_space == "env" and args.goal == "window":
        parser.error("--goal_space=env: only with --goal=last or --goal=hindsight")
    if args.components < 1:
        parser.error(f"--components: expected an integer >= 1, got {args.components}")
    if args.act == "mode" and args.head != "logistic":
        parser.error(f"--act=mode: only for --head=logistic, got --head={args.head}")
    if args.batch_windows < 1:
        parser.error(f"--batch_windows: expected an integer >= 1, got {args.batch_windows}")
    torch.set_num_threads(1)
    inputs, actions, last = training_arrays(args.dataset, args.goal, args.horizon, args.seed)
    print(
        f"{' + '.join(map(str, args.dataset))}: {len(inputs)} frames, goal={args.goal} horizon={args.horizon} head={args.head}"
    )
    arm_goal = slice(2 * FULL, 2 * FULL + F.STATE_DIM)  # the goal's robot dims
    if args.goal_space == "env":  # the goal's arm pose is left free: a constant (zero) input
        inputs[:, arm_goal] = 0.0
    torch.manual_seed(args.seed)  # before the model exists: the seed sets its initialisation too
    policy = MLPPolicy(inputs, actions, args.head, args.components, args.act)
    windows = WindowSampler(last, args.batch_windows, args.seed) if args.goal == "window" else None
    train(policy, inputs, actions, args.steps, args.seed, windows)
    make_step = make_actor(policy)
    suite, cells, total = load_suite(), [], 0
    for task in TASK_NAMES:
        wins = 0
        for inst in suite[task][: args.instances]:
            goal = np.asarray(inst.goal, np.float64).copy()
            if args.goal_space == "env":
                goal[: F.STATE_DIM] = 0.0
            run = rollout(task, inst, lambda obs, goal=goal: make_step(obs, goal))
            wins += run.success_at is not None
        cells.append(f"{task}:{wins}")
        total += wins
    n = len(TASK_NAMES) * args.instances
    print(" ".join(cells))
    print(f"success={total}/{n} ({100 * total / n:.1f} %)")


if __name__ == "__main__":
    main()
