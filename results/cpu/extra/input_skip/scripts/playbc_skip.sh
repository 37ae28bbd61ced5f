#!/usr/bin/env bash
# Play-BC 2x256 with input_skip_size on the cpu pipeline's human play, then 1 h of cloned play and its stats.
set -euo pipefail
cd /work/cpurun
OUT=/work/cpurun/outputs/sd
DATA=${DATA:-/work/cpurun/outputs/pipeline/cpu/data/human}
STEPS=${STEPS:-2500} TAG=${TAG:-play_bc_skip}
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
model=$OUT/models/$TAG
if [ ! -f "$model/checkpoints/last/pretrained_model/model.safetensors" ]; then
  rm -rf "$model"
  .venv/bin/lerobot-train --config_path=configs/train_play_bc_cpu.json --dataset.repo_id=local/human_play \
    --dataset.root=$DATA --dataset.video_backend=pyav --output_dir=$model --steps=$STEPS --batch_size=64 \
    --save_freq=$STEPS --log_freq=100 --seed=0 --policy.device=cpu --policy.push_to_hub=false --wandb.enable=false \
    --num_workers=0 "$@" > $OUT/logs/train_$TAG.log 2>&1
fi
if [ ! -f "$OUT/data/${TAG}_cloned_1h/done" ]; then
  rm -rf $OUT/data/${TAG}_cloned_1h
  .venv/bin/lerobot-play clone --policy.path=$model/checkpoints/last/pretrained_model --initial_states=$DATA \
    --output_dir=$OUT/data/${TAG}_cloned_1h --hours=1.0 --episode_seconds=60.0 --seed=0 --num_envs=64 --num_workers=1 \
    > $OUT/logs/clone_${TAG}.log 2>&1 && touch $OUT/data/${TAG}_cloned_1h/done
fi
.venv/bin/lerobot-play play-stats $OUT/data/${TAG}_cloned_1h/shards/shard-* > $OUT/logs/play_stats_${TAG}.txt 2>&1 || true
echo "$TAG done $(date -u +%H:%M:%S)"
