#!/usr/bin/env bash
# LMP runs: run.sh with the cpu pipeline's LMP sizes (latent 32, 128-unit posterior and prior). The runs
# themselves used a sed-made copy of run.sh with these flags inserted at the same place.
EXTRA="--policy.latent_dim=32 --policy.posterior_hidden_size=128 --policy.prior_hidden_size=128" \
  exec bash "$(dirname "$0")/run.sh" "$@"
