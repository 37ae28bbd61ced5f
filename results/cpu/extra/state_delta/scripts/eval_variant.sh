#!/usr/bin/env bash
# eval a checkpoint with policy overrides; usage: eval_variant.sh MODEL_DIR OUT_DIR [overrides...]
set -euo pipefail
cd /work/cpurun
M=$1; O=$2; shift 2
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
.venv/bin/python -m lerobot_play.pipeline.eval_cli --render_episodes=0 \
  --policy.path=$M/checkpoints/last/pretrained_model --env.type=playroom --env.task=all \
  --env.episode_length=240 --eval.n_episodes=5 --eval.batch_size=5 --eval.use_async_envs=false \
  --policy.device=cpu --seed=1000 --output_dir=$O "$@" > $O.log 2>&1
.venv/bin/lerobot-play eval-report --eval_info=$O/eval_info.json >> $O.log 2>&1
grep "18-task" $O.log
