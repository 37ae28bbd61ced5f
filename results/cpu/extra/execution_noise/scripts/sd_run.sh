#!/usr/bin/env bash
# GCBC/LMP on solver demos; usage: sd_run.sh TYPE DATA STEPS TAG [extra lerobot-train flags...]
set -euo pipefail
cd /work/cpurun
TYPE=$1 DATA=$2 STEPS=$3 TAG=$4; shift 4
OUT=/work/cpurun/outputs/sd
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
model=$OUT/models/$TAG
evaldir=$OUT/eval/$TAG
mkdir -p $OUT/logs
if [ ! -f "$model/checkpoints/last/pretrained_model/model.safetensors" ]; then
  rm -rf "$model"
  .venv/bin/lerobot-train --config_path=configs/train_${TYPE}_cpu.json --dataset.repo_id=local/sd \
    --dataset.root=$DATA --dataset.video_backend=pyav --output_dir=$model --steps=$STEPS --batch_size=64 \
    --save_freq=$STEPS --log_freq=100 --seed=${SEED:-0} --policy.device=cpu --policy.push_to_hub=false \
    --wandb.enable=false --policy.decoder_hidden_size=128 "$@" > $OUT/logs/train_${TAG}.log 2>&1
fi
if [ ! -f "$evaldir/eval_info.json" ]; then
  .venv/bin/python -m lerobot_play.pipeline.eval_cli --render_episodes=0 \
    --policy.path=$model/checkpoints/last/pretrained_model --env.type=playroom --env.task=all \
    --env.episode_length=240 --eval.n_episodes=5 --eval.batch_size=5 --eval.use_async_envs=false \
    --policy.device=cpu --seed=1000 --output_dir=$evaldir > $OUT/logs/eval_${TAG}.log 2>&1
  .venv/bin/lerobot-play eval-report --eval_info=$evaldir/eval_info.json >> $OUT/logs/eval_${TAG}.log 2>&1
fi
grep "18-task" $OUT/logs/eval_${TAG}.log || true
echo "$TAG done $(date -u +%H:%M:%S)"
