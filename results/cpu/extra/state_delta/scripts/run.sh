#!/usr/bin/env bash
# GCBC/LMP with state_delta_input on the cpu pipeline's 32-min human play; usage: run.sh TYPE LR CLIP SEED STEPS TAG
set -euo pipefail
cd /work/cpurun
TYPE=$1 LR=$2 CLIP=$3 SEED=$4 STEPS=$5 TAG=$6
OUT=/work/cpurun/outputs/delta
DATA=/work/cpurun/outputs/pipeline/cpu/data/human
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
model=$OUT/models/$TAG/seed$SEED
evaldir=$OUT/eval/$TAG/seed$SEED
mkdir -p $OUT/logs
if [ ! -f "$model/checkpoints/last/pretrained_model/model.safetensors" ]; then
  rm -rf "$model"
  .venv/bin/lerobot-train --config_path=configs/train_${TYPE}_cpu.json --dataset.repo_id=local/human \
    --dataset.root=$DATA --dataset.video_backend=pyav --output_dir=$model --steps=$STEPS --batch_size=64 \
    --save_freq=500 --log_freq=100 --seed=$SEED --policy.device=cpu --policy.push_to_hub=false \
    --wandb.enable=false --policy.decoder_hidden_size=128 ${EXTRA:-} --policy.state_delta_input=true \
    --policy.optimizer_lr=$LR --policy.optimizer_grad_clip_norm=$CLIP > $OUT/logs/train_${TAG}_seed$SEED.log 2>&1
fi
if [ ! -f "$evaldir/eval_info.json" ]; then
  .venv/bin/python -m lerobot_play.pipeline.eval_cli --render_episodes=0 \
    --policy.path=$model/checkpoints/last/pretrained_model --env.type=playroom --env.task=all \
    --env.episode_length=240 --eval.n_episodes=5 --eval.batch_size=5 --eval.use_async_envs=false \
    --policy.device=cpu --seed=1000 --output_dir=$evaldir > $OUT/logs/eval_${TAG}_seed$SEED.log 2>&1
  .venv/bin/lerobot-play eval-report --eval_info=$evaldir/eval_info.json >> $OUT/logs/eval_${TAG}_seed$SEED.log 2>&1
fi
echo "$TAG seed $SEED done $(date -u +%H:%M:%S)"
