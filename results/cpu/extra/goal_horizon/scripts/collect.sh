#!/usr/bin/env bash
# copy this study's outputs (eval JSON + reports, loss curves) from the run box into the repo's results folder
set -euo pipefail
DST=/work/main/results/cpu/extra/goal_horizon
mkdir -p $DST/eval $DST/training_loss
copy_eval() {  # SRC_DIR TAG
  [ -f $1/eval_info.json ] || return 0
  mkdir -p $DST/eval/$2; cp $1/eval_info.json $DST/eval/$2/
  for f in eval_report.md eval_report.png; do [ -f $1/$f ] && cp $1/$f $DST/eval/$2/; done
}
SD=/work/cpurun/outputs/sd LONG=/work/cpurun/outputs/long
for t in gcbc_skip_look160 gcbc_skip_look160_s1 gcbc_skip_look160_s2 gcbc_skip_look160_env gcbc_skip_look160_5k gcbc_skip_s1 gcbc_skip_s2 \
         human_gcbc_skipd_look160 human_gcbc_skipd_look160_s1 human_gcbc_skipd_look160_s2 \
         human_lmp_skip_delta_s1 human_lmp_skip_delta_s2; do
  copy_eval $SD/eval/$t $t
done
copy_eval $SD/eval2/skip5k_mode gcbc_skip_5k_mode
copy_eval $SD/eval2/skip5k_mean gcbc_skip_5k_mean
for s in 002500 005000; do copy_eval $LONG/eval/gcbc_sd_10k_$s human_gcbc_skip_delta_long_$s; done
loss_csv() {  # LOG TAG: lerobot prints steps >= 1000 rounded ("1K"), so number the every-100-steps lines
  { echo "step,loss"; grep -o "step:[0-9K.]* [^I]*loss:[0-9.]*" $1 | sed -E 's/.*loss:([0-9.]+)/\1/' | awk '{print NR*100","$1}'; } > $DST/training_loss/$2.csv
}
for t in gcbc_skip_look160 gcbc_skip_look160_s1 gcbc_skip_look160_s2 gcbc_skip_look160_env gcbc_skip_look160_5k gcbc_skip_s1 gcbc_skip_s2 \
         human_gcbc_skipd_look160 human_gcbc_skipd_look160_s1 human_gcbc_skipd_look160_s2 \
         human_lmp_skip_delta_s1 human_lmp_skip_delta_s2; do
  [ -f $SD/logs/train_$t.log ] && loss_csv $SD/logs/train_$t.log $t
done
loss_csv $LONG/logs/train_gcbc_sd_10k.log human_gcbc_skip_delta_long
ls $DST/eval
