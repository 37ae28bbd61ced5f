"""A per-step MLP Play-BC: pi(a | s_t, s_t - s_{t-1}) with the 10-logistic head, sampled; 30 one-minute episodes.

Episodes start from human frames (``HumanStartStates``, episode seeds 1000..1029); the task events are
counted with the same hindsight labelling as ``lerobot-play play-stats``.

    python experiments/diagnostics/mlp_clone.py HUMAN_DIR STEPS TEMPERATURE [nodelta]
"""

import sys
import time

import numpy as np
import torch
from mlp_closed_loop import MLPPolicy, train

from lerobot_play.datasets import features as F
from lerobot_play.datasets.human_play import make_play_env
from lerobot_play.datasets.labeling import count_events, hindsight_labels, load_play_arrays
from lerobot_play.rollout.initial_states import HumanStartStates

root, steps, temperature = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
nodelta = len(sys.argv) > 4
torch.set_num_threads(1)
arrays = load_play_arrays(root)
S, A, ep = arrays["states"], arrays["actions"], arrays["episode_index"]
first = np.r_[True, ep[1:] != ep[:-1]]
D = np.zeros_like(S)
D[~first] = (S[1:] - S[:-1])[~first[1:]]
X = S if nodelta else np.concatenate([S, D], 1)
policy = MLPPolicy(X, A, "logistic")
train(policy, X, A, steps, 0)
starts = HumanStartStates.from_dataset(root)
env = make_play_env()
generator = torch.Generator().manual_seed(0)
states, episodes = [], []
t0 = time.time()
for e in range(30):
    starts.reset(env, 1000 + e)
    s, previous = env.unwrapped.physics.observation_vector(), None
    for _ in range(1800):
        d = np.zeros(19) if previous is None else s - previous
        x = s if nodelta else np.concatenate([s, d])
        with torch.no_grad():
            m = (
                policy.net(policy.scale(x)[None])
                .sample(temperature=temperature, generator=generator)[0]
                .numpy()
            )
        a = (m + 1) / 2 * (policy.a_high - policy.a_low) + policy.a_low
        states.append(s)
        episodes.append(e)
        previous = s
        obs, _, terminated, truncated, _ = env.step(
            np.clip(a, F.ACTION_LOW, F.ACTION_HIGH).astype(np.float32)
        )
        s = np.concatenate([obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE]]).astype(np.float64)
        if terminated or truncated:
            break
print(f"rollout {time.time() - t0:.0f}s frames {len(states)}")
events = count_events(hindsight_labels(np.array(states), np.array(episodes)))
minutes = len(states) / 30 / 60
print(dict(sorted(events.items())))
print(f"tasks {len(events)}/18 events {sum(events.values())} per_min {sum(events.values()) / minutes:.2f}")
