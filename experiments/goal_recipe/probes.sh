#!/usr/bin/env bash
# The probe grid of docs/experiments/2026-12-23-goal-recipe.md: a per-step MLP (2 x 256, MSE, 20,000 steps of
# 256 frames, learner seed 0) per encoding x relabelling x amount of play, 10 instances per task of each suite.
#   experiments/goal_recipe/probes.sh DATA_DIR
# DATA_DIR gets h32 (record --minutes=32 --seed=0), h120a (--minutes=120 --seed=1), h120b (--seed=2).
set -euo pipefail
D=$(realpath -m "$1"); ROOT=$(cd "$(dirname "$0")/../.." && pwd); BIN=${BIN:-$ROOT/.venv/bin}
export HF_HUB_OFFLINE=1 CUDA_VISIBLE_DEVICES= OMP_NUM_THREADS=1
mkdir -p "$D/probes"
for spec in "h32 32 0" "h120a 120 1" "h120b 120 2"; do
  set -- $spec
  [ -f "$D/$1/meta/info.json" ] || "$BIN/lerobot-play" record --output_dir="$D/$1" --minutes=$2 --seed=$3 > "$D/$1.log" 2>&1
done
probe() { name=$1; shift; [ -f "$D/probes/$name.json" ] || "$BIN/python" "$ROOT/experiments/goal_recipe/probe.py" "$@" \
  --out="$D/probes/$name.json" > "$D/probes/$name.log" 2>&1; }
probe raw_h63 "$D/h32" --goal=hindsight:63 --encoding=raw
probe cont_h63 "$D/h32" --goal=hindsight:63
probe cont_h120 "$D/h32" --goal=hindsight:120
probe cont_h240 "$D/h32" --goal=hindsight:240
probe cont_event "$D/h32" --goal=event:63
probe cont_segment "$D/h32" --goal=segment:63
probe cont_atth63 "$D/h32" --goal=attempt+hindsight:63
probe cont_att "$D/h32" --goal=attempt
probe cont_att_120 "$D/h120a" --goal=attempt
probe cont_att_272 "$D/h32" "$D/h120a" "$D/h120b" --goal=attempt
