#!/bin/bash
# Resume the v5 Play-BC to 10,000 steps (stock --resume), clone 1 h from the 5,000 and 10,000-step checkpoints.
set -x
cd /work/main
D=/work/runs/s9/pbc
export HF_HUB_OFFLINE=1 CUDA_VISIBLE_DEVICES=
date
.venv/bin/lerobot-train --config_path=$D/train/checkpoints/last/pretrained_model/train_config.json --resume=true \
  --steps=10000 --save_freq=2500 > $D/train_resume.log 2>&1
date
for C in 005000 010000; do
  .venv/bin/lerobot-play clone --policy.path=$D/train/checkpoints/$C/pretrained_model --output_dir=$D/cloned_$C \
    --hours=1 --episode_seconds=60 --seed=0 --initial_states=/work/runs/s9/rec_v5r_s0 --num_workers=2 > $D/clone_$C.log 2>&1
  date
done
.venv/bin/lerobot-play play-stats /work/runs/s9/rec_v5r_s0 $D/cloned/dataset $D/cloned_005000/dataset $D/cloned_010000/dataset $D/random/dataset --json=$D/playstats_v5s0_long.json > $D/playstats_v5s0_long.txt 2>&1
date
