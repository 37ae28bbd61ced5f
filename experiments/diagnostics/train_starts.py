"""The demos MLP (``--goal=last``) rolled out from the demonstrations' own training starts and final states.

Same training as ``mlp_closed_loop.py DEMOS --goal=last`` (seed 0, 20,000 steps); then, for each task, its
first K demonstrations: ``PlayroomEnv(task).reset(seed=episode_seed)`` restores the demonstration's start,
the goal is its last state, 240 steps, success at the task's predicate.

    python experiments/diagnostics/train_starts.py DEMOS_DIR [K]
"""

import glob
import sys

import numpy as np
import pandas as pd
import torch
from mlp_closed_loop import MLPPolicy, make_actor, train, training_arrays

from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.envs.playroom.tasks import TASK_NAMES

root = sys.argv[1]
k = int(sys.argv[2]) if len(sys.argv) > 2 else 5
torch.set_num_threads(1)
inputs, actions, _ = training_arrays(root, "last", 63, 0)
policy = MLPPolicy(inputs, actions, "mse")
train(policy, inputs, actions, 20000, 0)
frames = pd.concat([pd.read_parquet(p) for p in sorted(glob.glob(root + "/data/*/*.parquet"))])
frames = frames.sort_values("index")
states = np.concatenate(
    [
        np.stack(frames["observation.state"].to_numpy()),
        np.stack(frames["observation.environment_state"].to_numpy()),
    ],
    axis=1,
)
seeds = frames.groupby("episode_index")["episode_seed"].first()
last_row = frames.groupby("episode_index")["index"].max()
make_step = make_actor(policy)
total, cells = 0, []
for task_index, task in enumerate(TASK_NAMES):
    episodes = [e for e in seeds.index if (seeds[e] - 300000) // 1000 == task_index][:k]
    wins = 0
    for e in episodes:
        goal = states[int(last_row[e])].astype(np.float64)
        env = PlayroomEnv(task=task, max_episode_steps=240, render_mode=None)
        obs, _ = env.reset(seed=int(seeds[e]))
        step = make_step(obs, goal)
        for _ in range(240):
            obs, _, terminated, truncated, info = env.step(step(obs))
            if info["is_success"]:
                wins += 1
                break
            if terminated or truncated:
                break
        env.close()
    cells.append(f"{task}:{wins}")
    total += wins
print(" ".join(cells))
print(f"train-start success={total}/{k * 18}")
