"""Render a short clip of cloned play: a live Play-BC unroll from a human start state (side camera).

usage: python docs/results/render_clip.py CKPT HUMAN_DATA OUT.mp4 [seconds] [seed]
Prints the tasks whose predicates fire during the clip (hindsight, from the clip's start).
"""

import sys
from pathlib import Path

import numpy as np
import torch

from lerobot_play.datasets.labeling import count_events, hindsight_labels
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.policies.play_bc.actor import PlayBCActor
from lerobot_play.rollout.initial_states import HumanStartStates
from lerobot_play.scripts.demo import write_video

ckpt, human, out = sys.argv[1:4]
seconds = float(sys.argv[4]) if len(sys.argv) > 4 else 8.0
seed = int(sys.argv[5]) if len(sys.argv) > 5 else 0
torch.manual_seed(seed)
torch.set_num_threads(1)
steps = int(seconds * 30)
env = PlayroomEnv(max_episode_steps=steps + 10, render_size=(120, 160), terminate_on_success=False)
HumanStartStates.from_dataset(human).reset(env, episode_seed=seed)
actor = PlayBCActor.from_pretrained(ckpt)
actor.reset()
obs = env._observe()
frames, states = [], []
for t in range(steps):
    states.append(np.concatenate([obs["agent_pos"], obs["environment_state"]]))
    if t % 2 == 0:
        frames.append(env.render())
    action = actor.act(obs["agent_pos"][None], obs["environment_state"][None])[0]
    obs, _, terminated, truncated, _ = env.step(action)
    if terminated or truncated:
        break
path = write_video(frames, Path(out), fps=15)
events = count_events(hindsight_labels(np.array(states), np.zeros(len(states), dtype=int)))
print(
    f"wrote {path} ({path.stat().st_size} bytes, {len(frames)} frames at 15 fps); tasks in clip: {dict(events)}"
)
