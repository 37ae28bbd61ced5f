"""Teacher-forced action fit of a trained play policy (play_bc, lmp, gcbc) on windows of a play dataset.

For 32 random 64-step windows of one episode each (and the frame before each, the previous state of
``state_delta_input``), the policy's training forward pass (true states; for the
goal-conditioned ones the window's last state as goal; for LMP the plan z from the posterior mean, the prior
mean, or zero) gives an action distribution per step. Printed per action dimension: the correlation of the
distribution's mean with the recorded action (steps 8-63, after the recurrent warm-up), the ratio of their
standard deviations, and the NLL per step. A policy that uses its inputs has correlations near 1; one that
only learnt the marginal action distribution has correlations near 0 and a std ratio near 0.

The same check on the data itself: the correlation of a_t with the previous state change s_t - s_{t-1}
(what a policy can read from two consecutive states) is printed for the position dimensions.

Usage: ``python results/cpu/diagnostics/teacher_forced_fit.py CHECKPOINT_DIR DATASET_ROOT``
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import torch
from lerobot.datasets import LeRobotDataset
from lerobot.policies.factory import make_pre_post_processors

from lerobot_play.policies.common.goal_policy import windows_from_batch
from lerobot_play.policies.gcbc.modeling_gcbc import GCBCPolicy
from lerobot_play.policies.lmp.modeling_lmp import LMPPolicy
from lerobot_play.policies.play_bc.modeling_play_bc import PlayBCPolicy

WINDOWS, T, WARMUP = 32, 64, 8


def _corr(p: np.ndarray, y: np.ndarray) -> list[float]:
    return [
        float(np.corrcoef(p[:, d], y[:, d])[0, 1]) if p[:, d].std() > 0 else 0.0 for d in range(y.shape[1])
    ]


def _report(name: str, dist, actions: torch.Tensor) -> None:
    pred = dist.mean()[:, WARMUP:].reshape(-1, actions.shape[-1]).numpy()
    true = actions[:, WARMUP:].reshape(-1, actions.shape[-1]).numpy()
    nll = -dist.log_prob(actions).sum(-1).mean().item()
    ratio = pred.std(0) / (true.std(0) + 1e-9)
    print(
        f"{name:24s} corr {np.round(_corr(pred, true), 2)}  std ratio {np.round(ratio, 2)}  nll/step {nll:.2f}"
    )


def main(checkpoint: str, root: str) -> None:
    torch.set_num_threads(1)
    kind = json.loads(Path(checkpoint, "config.json").read_text())["type"]
    cls = {"play_bc": PlayBCPolicy, "lmp": LMPPolicy, "gcbc": GCBCPolicy}[kind]
    policy = cls.from_pretrained(checkpoint).eval()
    pre, _ = make_pre_post_processors(policy.config, pretrained_path=checkpoint)
    hf = LeRobotDataset("local/fit", root=root, video_backend="pyav").hf_dataset.with_format("numpy")
    s, e, a = (np.stack(hf[k]) for k in ("observation.state", "observation.environment_state", "action"))
    episode = np.asarray(hf["episode_index"])
    rng, starts = np.random.default_rng(0), []
    while len(starts) < WINDOWS:  # T + 1 frames: the first is the state before the window
        i = int(rng.integers(0, len(s) - T - 1))
        if episode[i] == episode[i + T]:
            starts.append(i)
    idx = np.array([np.arange(i, i + T + 1) for i in starts])  # (W, T + 1)
    batch = pre(
        {
            "observation.state": torch.tensor(s[idx]),
            "observation.environment_state": torch.tensor(e[idx]),
            "action": torch.tensor(a[idx]),
        }
    )
    print(f"{kind} {checkpoint}: {WINDOWS} windows x {T} steps of {root}")
    with torch.no_grad():
        if kind == "play_bc":
            inputs, _, actions, _ = policy._training_windows(batch)
            _report("teacher-forced", policy.model(inputs[:, 1:], inputs[:, 0]), actions[:, 1:])
        elif kind == "gcbc":
            w = windows_from_batch(policy.config, batch)
            dist = policy.decoder(w.states[:, 1:], w.goal, previous=w.states[:, 0])
            _report("teacher-forced", dist, w.actions[:, 1:])
        else:
            w = windows_from_batch(policy.config, batch)
            states, actions = w.states[:, 1:], w.actions[:, 1:]
            prior = policy.model.proposal(states[:, 0], w.goal)
            posterior = policy.model.recognition(states, actions, w.lengths - 1)
            for name, z in (
                ("z = posterior mean", posterior.mean),
                ("z = prior mean", prior.mean),
                ("z = 0", torch.zeros_like(prior.mean)),
            ):
                _report(name, policy.model.decoder(states, w.goal, z, w.states[:, 0]), actions)
    same = episode[1:-1] == episode[:-2]
    velocity, action = (s[1:-1] - s[:-2])[same], a[1:-1][same]
    print("data: corr(a_t, s_t - s_{t-1}) for x, y, z:", np.round(_corr(velocity[:, :3], action[:, :3]), 2))


if __name__ == "__main__":
    main(*sys.argv[1:3])
