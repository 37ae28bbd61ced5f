"""Where the scripted operator's control steps go: share of steps, starts and mean duration per behaviour.

python op_time.py [FREE_PLAY_WEIGHT]   (10 simulated minutes, operator stream seed 0, env seed 1)
"""

import collections
import sys

from lerobot_play.datasets import features as F
from lerobot_play.datasets.human_play import make_play_env, stream_seed
from lerobot_play.operators.play_operator import PlayOperator

free_play_weight = float(sys.argv[1]) if len(sys.argv) > 1 else 1.0
env = make_play_env()
op = PlayOperator(seed=stream_seed(0, 0), free_play_weight=free_play_weight)
obs, _ = env.reset(seed=1)
op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
steps = collections.Counter()
for _ in range(18000):
    action = op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    steps[op.behaviour] += 1
    obs, _, terminated, _, _ = env.step(action)
    if terminated:
        obs, _ = env.reset()
        op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
total = sum(steps.values())
for name, n in steps.most_common():
    starts = op.started[name]
    print(f"{name:22s} {100 * n / total:5.1f}% steps, {starts} starts, {n / max(starts, 1) / 30:.1f} s each")
