#!/usr/bin/env bash
# Play-BC 2x256 with state_delta_input on the cpu pipeline's human play, then 1 h of cloned play and its stats.
set -euo pipefail
cd /work/cpurun
OUT=/work/cpurun/outputs/delta
DATA=/work/cpurun/outputs/pipeline/cpu/data/human
LR=${LR:-5e-4} STEPS=${STEPS:-2500}
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
model=$OUT/models/play_bc_delta
if [ ! -f "$model/checkpoints/last/pretrained_model/model.safetensors" ]; then
  rm -rf "$model"
  .venv/bin/lerobot-train --config_path=configs/train_play_bc_cpu.json --dataset.repo_id=local/human_play \
    --dataset.root=$DATA --dataset.video_backend=pyav --output_dir=$model --steps=$STEPS --batch_size=64 \
    --save_freq=625 --log_freq=100 --seed=0 --policy.device=cpu --policy.push_to_hub=false --wandb.enable=false \
    --num_workers=0 --policy.state_delta_input=true --policy.optimizer_lr=$LR --policy.optimizer_grad_clip_norm=1.0 \
    > $OUT/logs/train_play_bc_delta.log 2>&1
fi
if [ ! -f "$OUT/data/cloned_1h/done" ]; then
  .venv/bin/lerobot-play clone --policy.path=$model/checkpoints/last/pretrained_model --initial_states=$DATA \
    --output_dir=$OUT/data/cloned_1h --hours=1.0 --episode_seconds=60.0 --seed=0 --num_envs=64 --num_workers=1 \
    > $OUT/logs/clone_1h.log 2>&1 && touch $OUT/data/cloned_1h/done
fi
.venv/bin/lerobot-play play-stats $OUT/data/cloned_1h/shards/shard-* > $OUT/logs/play_stats_cloned_1h.txt 2>&1 || true
echo "play_bc delta done $(date -u +%H:%M:%S)"
