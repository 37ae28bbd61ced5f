#!/usr/bin/env bash
# Chains (2-5 subtasks, 24 chains each) and start-pose perturbation sweep for the cpu pipeline's LMP (human, seed 0).
set -euo pipefail
cd /work/cpurun
CKPT=/work/cpurun/outputs/pipeline/cpu/models/lmp/human/seed0/checkpoints/last/pretrained_model
O=/work/cpurun/outputs/chains_robust
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
E=".venv/bin/python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$CKPT --env.type=playroom --eval.use_async_envs=false --policy.device=cpu --seed=1000"
$E --env.task=chains --eval.n_episodes=24 --eval.batch_size=8 --output_dir=$O/chains > $O/chains.log 2>&1
.venv/bin/lerobot-play eval-report --eval_info=$O/chains/eval_info.json >> $O/chains.log 2>&1
echo "chains done $(date -u +%H:%M:%S)"
for R in 0 0.2 0.4; do
  $E --env.task=all --env.reset_mode=neutral --env.ee_perturbation_m=$R --env.episode_length=240 \
    --eval.n_episodes=5 --eval.batch_size=5 --output_dir=$O/robust_$R > $O/robust_$R.log 2>&1
  echo "R=$R done $(date -u +%H:%M:%S)"
done
.venv/bin/lerobot-play eval-report --sweep_values=[0,0.2,0.4] \
  --sweep_eval_infos=[$O/robust_0/eval_info.json,$O/robust_0.2/eval_info.json,$O/robust_0.4/eval_info.json] \
  --sweep_label=ee_perturbation_m --output_dir=$O/robust_sweep > $O/sweep.log 2>&1 || echo "sweep report failed"
