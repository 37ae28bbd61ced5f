#!/usr/bin/env bash
# two lanes of mlp_closed_loop runs
source /work/main/.venv/bin/activate
cd /work/main/results/cpu/diagnostics
export OMP_NUM_THREADS=1
D=/work/cpurun/outputs/sd/demos30; H=/work/cpurun/outputs/pipeline/cpu/data/human; O=/work/exp/s6/mcl
lane1() {
  python /work/exp/s6/train_starts.py $D 5 > $O/train_starts.txt 2>&1
  python mlp_closed_loop.py $D --goal=last --seed=1 > $O/demos_last_s1.txt 2>&1
  python mlp_closed_loop.py $D --goal=hindsight --seed=1 > $O/demos_h63_s1.txt 2>&1
  python mlp_closed_loop.py $H --goal=hindsight --seed=1 > $O/human_h63_s1.txt 2>&1
  python mlp_closed_loop.py $D --goal=last --head=logistic --seed=0 > $O/demos_last_logistic_s0.txt 2>&1
}
lane2() {
  python mlp_closed_loop.py $H --goal=hindsight --seed=0 > $O/human_h63_s0.txt 2>&1
  python mlp_closed_loop.py $D --goal=last --seed=2 > $O/demos_last_s2.txt 2>&1
  python mlp_closed_loop.py $D --goal=hindsight --seed=2 > $O/demos_h63_s2.txt 2>&1
  python mlp_closed_loop.py $H --goal=hindsight --seed=2 > $O/human_h63_s2.txt 2>&1
  python mlp_closed_loop.py $H --goal=hindsight --horizon=160 --seed=0 > $O/human_h160_s0.txt 2>&1
}
lane1 & lane2 & wait
echo done > $O/ALL_DONE
