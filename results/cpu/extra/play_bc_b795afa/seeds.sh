#!/bin/bash
# Clone seeds 1 and 2 of the 20,000-step checkpoint and random seeds 1 and 2, shipped code.
set -x
cd /work/main
D=/work/runs/s9/pbc
O=/work/runs/s10/pbc
H=/work/runs/s9/rec_v5r_s0
export HF_HUB_OFFLINE=1 CUDA_VISIBLE_DEVICES=
for S in 1 2; do
  .venv/bin/lerobot-play clone --policy.path=$D/train/checkpoints/020000/pretrained_model --output_dir=$O/cloned_020000_resolve_seed$S \
    --hours=1 --episode_seconds=60 --seed=$S --initial_states=$H --num_workers=2 > $O/clone_020000_resolve_seed$S.log 2>&1
  .venv/bin/lerobot-play random --reference=$H --output_dir=$O/random_resolve_seed$S --hours=1 --episode_seconds=60 --seed=$S --num_workers=2 > $O/random_resolve_seed$S.log 2>&1
done
.venv/bin/lerobot-play play-stats $H $O/cloned_020000_resolve/dataset $O/cloned_020000_resolve_seed1/dataset $O/cloned_020000_resolve_seed2/dataset $O/random_resolve/dataset $O/random_resolve_seed1/dataset $O/random_resolve_seed2/dataset --json=$O/playstats_v5s0_20k_seeds.json > $O/playstats_v5s0_20k_seeds.txt 2>&1
date
