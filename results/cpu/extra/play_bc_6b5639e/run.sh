#!/bin/bash
# Play-BC (cpu config, 2,500 steps, batch 64) on operator-v5 seed-0 human play (portable numerics), 1 h cloned vs 1 h random.
# As run at commit 6b5639e; HUMAN = /work/runs/s9/rec_v5r_s0 (`lerobot-play --numerics=portable record --minutes=32 --seed=0`).
set -x
cd /work/main
D=/work/runs/s9/pbc
export HF_HUB_OFFLINE=1 CUDA_VISIBLE_DEVICES=
date
.venv/bin/lerobot-train --config_path=configs/train_play_bc_cpu.json \
  --dataset.repo_id=local/human_v5s0 --dataset.root=/work/runs/s9/rec_v5r_s0 --output_dir=$D/train \
  --policy.device=cpu --policy.push_to_hub=false --wandb.enable=false \
  --steps=2500 --batch_size=64 --num_workers=0 --save_freq=2500 --log_freq=100 --seed=0 > $D/train.log 2>&1
date
.venv/bin/lerobot-play clone --policy.path=$D/train/checkpoints/last/pretrained_model --output_dir=$D/cloned \
  --hours=1 --episode_seconds=60 --seed=0 --initial_states=/work/runs/s9/rec_v5r_s0 --num_workers=2 > $D/clone.log 2>&1
date
.venv/bin/lerobot-play random --reference=/work/runs/s9/rec_v5r_s0 --output_dir=$D/random --hours=1 --episode_seconds=60 --seed=0 --num_workers=2 > $D/random.log 2>&1
date
.venv/bin/lerobot-play play-stats /work/runs/s9/rec_v5r_s0 $D/cloned/dataset $D/random/dataset --json=$D/playstats_v5s0.json > $D/playstats_v5s0.txt 2>&1
date
