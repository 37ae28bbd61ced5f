#!/usr/bin/env bash
# LMP skip+delta (pipeline size) on the human play, seeds given as args, one after the other
set -euo pipefail
H=/work/cpurun/outputs/pipeline/cpu/data/human
for s in "$@"; do
  SEED=$s bash /work/exp/sd_run.sh lmp $H 1000 human_lmp_skip_delta_s$s --policy.input_skip_size=256 --policy.optimizer_lr=1e-3 --policy.optimizer_grad_clip_norm=10 --policy.latent_dim=32 --policy.posterior_hidden_size=128 --policy.prior_hidden_size=128
done
