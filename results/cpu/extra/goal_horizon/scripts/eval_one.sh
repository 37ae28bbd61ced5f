#!/usr/bin/env bash
# eval_one.sh CKPT OUTDIR [extra flags]
set -euo pipefail
cd /work/cpurun
CK=$1 ED=$2; shift 2
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
mkdir -p $(dirname $ED)
.venv/bin/python -m lerobot_play.pipeline.eval_cli --render_episodes=0 \
  --policy.path=$CK --env.type=playroom --env.task=all \
  --env.episode_length=240 --eval.n_episodes=5 --eval.batch_size=5 --eval.use_async_envs=false \
  --policy.device=cpu --seed=1000 --output_dir=$ED "$@" > $ED.log 2>&1
.venv/bin/lerobot-play eval-report --eval_info=$ED/eval_info.json >> $ED.log 2>&1
echo "$ED: $(grep '18-task' $ED.log | head -1)"
