#!/usr/bin/env bash
# copy the input-skip study's outputs from /work/cpurun/outputs/sd into the repo's results folder
set -euo pipefail
SRC=/work/cpurun/outputs/sd
DST=/work/main/results/cpu/extra/input_skip
mkdir -p $DST/eval $DST/diagnostics $DST/probe $DST/training_loss $DST/scripts
for d in $SRC/eval/*/; do
  t=$(basename $d); [ -f $d/eval_info.json ] || continue
  mkdir -p $DST/eval/$t; cp $d/eval_info.json $DST/eval/$t/
  for f in eval_report.md eval_report.png; do [ -f $d/$f ] && cp $d/$f $DST/eval/$t/; done
done
for f in $SRC/tf_*.txt $SRC/gp_*.txt; do [ -s $f ] && cp $f $DST/diagnostics/; done
for f in $SRC/probe_*.txt; do [ -s $f ] && cp $f $DST/probe/; done
for f in $SRC/logs/train_*.log; do
  t=$(basename $f .log); t=${t#train_}
  # lerobot logs every --log_freq=100 steps and prints steps >= 1000 rounded ("1K"): number the lines instead
  { echo "step,loss"; grep -o "step:[0-9K.]* [^I]*loss:[0-9.]*" $f | sed -E 's/.*loss:([0-9.]+)/\1/' | awk '{print NR*100","$1}'; } > $DST/training_loss/$t.csv
done
ls -R $DST | head -50
