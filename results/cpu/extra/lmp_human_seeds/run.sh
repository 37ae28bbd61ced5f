#!/usr/bin/env bash
# Seeds 1 and 2 of LMP (human only) next to the pipeline's seed 0, then GCBC seeds 1-2 (seed 0 done by gcbc/run.sh).
set -euo pipefail
cd /work/cpurun
DATA=/work/cpurun/outputs/pipeline/cpu/data/human
OUT=/work/cpurun/outputs/extra_seeds
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
for seed in 1 2; do
  model=$OUT/lmp/human/seed$seed; evaldir=$OUT/eval/lmp/human/seed$seed
  rm -rf $model
  .venv/bin/lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human --dataset.root=$DATA \
    --dataset.video_backend=pyav --output_dir=$model --steps=1000 --batch_size=64 --save_freq=250 --log_freq=100 \
    --seed=$seed --policy.device=cpu --policy.push_to_hub=false --wandb.enable=false --policy.latent_dim=32 \
    --policy.posterior_hidden_size=128 --policy.prior_hidden_size=128 --policy.decoder_hidden_size=128 > $OUT/lmp_train_seed$seed.log 2>&1
  .venv/bin/python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$model/checkpoints/last/pretrained_model \
    --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=5 --eval.batch_size=5 \
    --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$evaldir > $OUT/lmp_eval_seed$seed.log 2>&1
  .venv/bin/lerobot-play eval-report --eval_info=$evaldir/eval_info.json >> $OUT/lmp_eval_seed$seed.log 2>&1
  echo "lmp seed $seed: $(grep '18-task average' $evaldir/eval_report.md) $(date -u +%H:%M:%S)"
done
bash outputs/gcbc/run.sh
