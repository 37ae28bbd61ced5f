#!/usr/bin/env bash
# GCBC baseline on the cpu pipeline's human play: same data, decoder size, steps, batch, seeds and eval as its LMP.
set -euo pipefail
cd /work/cpurun
OUT=/work/cpurun/outputs/gcbc
DATA=/work/cpurun/outputs/pipeline/cpu/data/human
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
for seed in ${SEEDS:-0 1 2}; do
  model=$OUT/models/human/seed$seed
  evaldir=$OUT/eval/human/seed$seed
  if [ ! -f "$model/checkpoints/001000/pretrained_model/model.safetensors" ]; then
    rm -rf "$model"
    .venv/bin/lerobot-train --config_path=configs/train_gcbc_cpu.json --dataset.repo_id=local/human \
      --dataset.root=$DATA --dataset.video_backend=pyav --output_dir=$model --steps=1000 --batch_size=64 \
      --save_freq=250 --log_freq=100 --seed=$seed --policy.device=cpu --policy.push_to_hub=false \
      --wandb.enable=false --policy.decoder_hidden_size=128 > $OUT/train_seed$seed.log 2>&1
  fi
  if [ ! -f "$evaldir/eval_info.json" ]; then
    .venv/bin/python -m lerobot_play.pipeline.eval_cli --render_episodes=0 \
      --policy.path=$model/checkpoints/last/pretrained_model --env.type=playroom --env.task=all \
      --env.episode_length=240 --eval.n_episodes=5 --eval.batch_size=5 --eval.use_async_envs=false \
      --policy.device=cpu --seed=1000 --output_dir=$evaldir > $OUT/eval_seed$seed.log 2>&1
    .venv/bin/lerobot-play eval-report --eval_info=$evaldir/eval_info.json >> $OUT/eval_seed$seed.log 2>&1
  fi
  echo "seed $seed done $(date -u +%H:%M:%S)"
done
