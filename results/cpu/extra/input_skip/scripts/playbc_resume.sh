#!/usr/bin/env bash
# resume the Play-BC + skip run (2,500 steps) to 5,000 steps with stock lerobot-train --resume, then 1 h cloned + stats
set -euo pipefail
cd /work/cpurun
OUT=/work/cpurun/outputs/sd
DATA=/work/cpurun/outputs/pipeline/cpu/data/human
TAG=play_bc_skip_5k
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
model=$OUT/models/$TAG
.venv/bin/lerobot-train --config_path=$model/checkpoints/last/pretrained_model/train_config.json --resume=true \
  --output_dir=$model --steps=5000 --save_freq=2500 > $OUT/logs/train_$TAG.log 2>&1
rm -rf $OUT/data/${TAG}_cloned_1h
.venv/bin/lerobot-play clone --policy.path=$model/checkpoints/last/pretrained_model --initial_states=$DATA \
  --output_dir=$OUT/data/${TAG}_cloned_1h --hours=1.0 --episode_seconds=60.0 --seed=0 --num_envs=64 --num_workers=2 \
  > $OUT/logs/clone_${TAG}.log 2>&1 && touch $OUT/data/${TAG}_cloned_1h/done
.venv/bin/lerobot-play play-stats $DATA $OUT/data/play_bc_skip_cloned_1h/shards/shard-* $OUT/data/${TAG}_cloned_1h/shards/shard-* > $OUT/logs/play_stats_${TAG}.txt 2>&1 || true
echo "$TAG done $(date -u +%H:%M:%S)"
