#!/usr/bin/env bash
# breadth.sh CODE_DIR SEED TAG: record 32 min with the code in CODE_DIR, print play-stats summary
set -euo pipefail
export OMP_NUM_THREADS=1 HF_HUB_OFFLINE=1
CODE=$1 SEED=$2 TAG=$3
D=/work/cpurun/outputs/s7/$TAG
cd $CODE
[ -f $D/meta/info.json ] || /work/cpurun/.venv/bin/python -c "import sys; from lerobot_play.scripts.record import main; main(sys.argv[1:])" --output_dir=$D --minutes=32 --seed=$SEED > /dev/null 2>&1
/work/cpurun/.venv/bin/python -c "import sys; from lerobot_play.scripts.play_stats import main; main(sys.argv[1:])" $D 2>&1 | grep -v WARN | sed -n 1,24p
