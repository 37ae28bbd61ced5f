#!/bin/bash
# Resume the v5 Play-BC of play_bc_6b5639e (10,000 steps) to the CPU config's full 20,000 steps (stock --resume).
set -x
cd /work/main
D=/work/runs/s9/pbc
O=/work/runs/s10/pbc
export HF_HUB_OFFLINE=1 CUDA_VISIBLE_DEVICES=
date
.venv/bin/lerobot-train --config_path=$D/train/checkpoints/last/pretrained_model/train_config.json --resume=true \
  --steps=20000 --save_freq=5000 > $O/train_resume20k.log 2>&1
date
# (cloning and play-stats: clone.sh)
