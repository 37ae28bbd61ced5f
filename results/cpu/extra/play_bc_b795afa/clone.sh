#!/bin/bash
# 1 h of cloned play from the 15,000 and 20,000-step checkpoints with the code of 6b5639e (clip-only IK, for
# comparison with the 2,500-10,000 rows), then 10,000 / 20,000 and random actions with the shipped code.
# /work/runs/s10/wt: `git worktree add --detach /work/runs/s10/wt fb02f63` (clip-only IK).
set -x
cd /work/main
D=/work/runs/s9/pbc
O=/work/runs/s10/pbc
H=/work/runs/s9/rec_v5r_s0
export HF_HUB_OFFLINE=1 CUDA_VISIBLE_DEVICES=
date
for C in 015000 020000; do
  PYTHONPATH=/work/runs/s10/wt .venv/bin/lerobot-play clone --policy.path=$D/train/checkpoints/$C/pretrained_model --output_dir=$O/cloned_$C \
    --hours=1 --episode_seconds=60 --seed=0 --initial_states=$H --num_workers=2 > $O/clone_$C.log 2>&1
  date
done
for C in 010000 020000; do
  .venv/bin/lerobot-play clone --policy.path=$D/train/checkpoints/$C/pretrained_model --output_dir=$O/cloned_${C}_resolve \
    --hours=1 --episode_seconds=60 --seed=0 --initial_states=$H --num_workers=2 > $O/clone_${C}_resolve.log 2>&1
  date
done
.venv/bin/lerobot-play random --reference=$H --output_dir=$O/random_resolve --hours=1 --episode_seconds=60 --seed=0 --num_workers=2 > $O/random_resolve.log 2>&1
date
PYTHONPATH=/work/runs/s10/wt .venv/bin/lerobot-play play-stats $H $D/cloned/dataset $D/cloned_005000/dataset $D/cloned_010000/dataset $O/cloned_015000/dataset $O/cloned_020000/dataset $D/random/dataset --json=$O/playstats_v5s0_20k.json > $O/playstats_v5s0_20k.txt 2>&1
.venv/bin/lerobot-play play-stats $H $O/cloned_010000_resolve/dataset $O/cloned_020000_resolve/dataset $O/random_resolve/dataset --json=$O/playstats_v5s0_resolve.json > $O/playstats_v5s0_resolve.txt 2>&1
date
