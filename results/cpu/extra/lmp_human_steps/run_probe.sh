#!/usr/bin/env bash
# Training-budget probe: the cpu pipeline's human-only LMP (seed 0), resumed from step 1000 to 4000 with stock
# --resume=true, each 1000-step checkpoint evaluated with the pipeline's eval flags.
set -euo pipefail
cd /work/cpurun
P=/work/cpurun/outputs/probe
M=$P/lmp_human_seed0
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
.venv/bin/lerobot-train --config_path=$M/checkpoints/last/pretrained_model/train_config.json --resume=true \
  --output_dir=$M --steps=4000 --save_freq=1000 > $P/train.log 2>&1 &
TRAIN=$!
for step in 002000 003000 004000; do
  while [ ! -f "$M/checkpoints/$step/pretrained_model/model.safetensors" ]; do sleep 10; done
  sleep 5
  .venv/bin/python -m lerobot_play.pipeline.eval_cli --render_episodes=0 \
    --policy.path=$M/checkpoints/$step/pretrained_model --env.type=playroom --env.task=all \
    --env.episode_length=240 --eval.n_episodes=5 --eval.batch_size=5 --eval.use_async_envs=false \
    --policy.device=cpu --seed=1000 --output_dir=$P/eval/step$step > $P/eval_$step.log 2>&1
  .venv/bin/lerobot-play eval-report --eval_info=$P/eval/step$step/eval_info.json >> $P/eval_$step.log 2>&1
  echo "step $step: $(grep '18-task average' $P/eval/step$step/eval_report.md) $(date -u +%H:%M:%S)"
done
wait $TRAIN
