#!/usr/bin/env bash
source /work/cpurun/.venv/bin/activate
cd /work/cpurun
export OMP_NUM_THREADS=1
CK=outputs/sd/models/play_bc_skip/checkpoints/002500/pretrained_model
for T in 1.0 0.5 0.75 0.25; do
  lerobot-play clone --policy.path=$CK --initial_states=outputs/pipeline/cpu/data/human \
    --output_dir=outputs/s6/clone_t$T --hours=0.5 --episode_seconds=60 --seed=0 --num_workers=1 --temperature=$T > outputs/s6/clone_t$T.log 2>&1
done
echo done > outputs/s6/TEMPS_DONE
