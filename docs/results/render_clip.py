"""Render a short clip of cloned play: a live Play-BC unroll from a human start state (side camera).

usage: python docs/results/render_clip.py CKPT HUMAN_DATA OUT.mp4 [seconds] [seed]
Prints the tasks whose predicates fire during the clip (hindsight, from the clip's start).
"""

import sys
from pathlib import Path

import av
import numpy as np
import torch

from lerobot_play.datasets.labeling import count_events, hindsight_labels
from lerobot_play.envs.playroom.env import PlayroomEnv
from lerobot_play.rollout.actors import PolicyActor
from lerobot_play.rollout.initial_states import HumanStartStates

ckpt, human, out = sys.argv[1:4]
seconds = float(sys.argv[4]) if len(sys.argv) > 4 else 8.0
seed = int(sys.argv[5]) if len(sys.argv) > 5 else 0
torch.manual_seed(seed)
torch.set_num_threads(1)
steps = int(seconds * 30)
env = PlayroomEnv(max_episode_steps=steps + 10, render_size=(120, 160), terminate_on_success=False)
HumanStartStates.from_dataset(human).reset(env, episode_seed=seed)
actor = PolicyActor(ckpt, types=("play_bc",))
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
path = Path(out)
with av.open(str(path), mode="w") as container:  # H.264 MP4 (PyAV, installed with LeRobot)
    stream = container.add_stream("libx264" if "libx264" in av.codecs_available else "mpeg4", rate=15)
    stream.height, stream.width = frames[0].shape[:2]
    stream.pix_fmt = "yuv420p"
    for frame in frames:
        container.mux(stream.encode(av.VideoFrame.from_ndarray(frame, format="rgb24")))
    container.mux(stream.encode())
events = count_events(hindsight_labels(np.array(states), np.zeros(len(states), dtype=int)))
print(
    f"wrote {path} ({path.stat().st_size} bytes, {len(frames)} frames at 15 fps); tasks in clip: {dict(events)}"
)
