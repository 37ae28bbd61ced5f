#!/usr/bin/env bash
# The CPU recipe of the goal-conditioned policies (configs/train_{lmp,gcbc}_cpu.json) on 32 min of scripted
# human play, trained by stock lerobot-train and evaluated by stock lerobot-eval under both protocols
# (neutral start and play start), 18 tasks x EPISODES episodes each.
#
#   experiments/goal_recipe/run.sh OUT POLICY SEED [DATASET]
#
# POLICY: lmp or gcbc. DATASET (default OUT/human, recorded here with --minutes=32 --seed=0). STEPS (default:
# the config's) and EPISODES (default 20) from the environment. Resumable: finished stages are skipped.
set -euo pipefail
OUT=$(realpath -m "$1"); POLICY=$2; SEED=$3; DATA=$(realpath -m "${4:-$OUT/human}")
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${BIN:-$ROOT/.venv/bin}
EPISODES=${EPISODES:-20}
export HF_HUB_OFFLINE=1 CUDA_VISIBLE_DEVICES= OMP_NUM_THREADS=1
mkdir -p "$OUT"
[ -f "$DATA/meta/info.json" ] || "$BIN/lerobot-play" record --output_dir="$DATA" --minutes=32 --seed=0 \
  > "$OUT/record.log" 2>&1
RUN="$OUT/${POLICY}_seed$SEED"
CKPT="$RUN/checkpoints/last/pretrained_model"
steps=()
[ -n "${STEPS:-}" ] && steps=(--steps="$STEPS")
[ -f "$CKPT/model.safetensors" ] || "$BIN/lerobot-train" --config_path="$ROOT/configs/train_${POLICY}_cpu.json" \
  --dataset.repo_id=local/human --dataset.root="$DATA" "${steps[@]}" --seed="$SEED" --policy.device=cpu \
  --trackio.enable=false --output_dir="$RUN" > "$OUT/train_${POLICY}_seed$SEED.log" 2>&1
cd "$OUT"
for suite in neutral play; do
  EVAL="$OUT/eval_${POLICY}_${suite}_seed$SEED"
  [ -f "$EVAL/eval_info.json" ] || "$BIN/python" -m lerobot_play.pipeline.eval_cli --render_episodes=0 \
    --policy.path="$CKPT" --env.type=playroom --env.task=all --env.suite=$suite --eval.n_episodes="$EPISODES" \
    --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir="$EVAL" \
    > "$EVAL.log" 2>&1
done
