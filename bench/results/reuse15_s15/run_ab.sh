#!/bin/sh
# The dam break's goal row (bench/issue12_goals.sh's "dam": 2x10^4 fluid particles, PA-AMG,
# reuse off and on, 20 steps after 5 warm-up steps, 1 thread), main's pamg-bench and the
# branch's alternating, one process each; dam13's summarise.py reads the CSVs:
#   bench/results/dam13_s13/summarise.py bench/results/reuse15_s15/ab_*.csv
# usage: run_ab.sh BASE_BIN BRANCH_BIN ROUNDS [TAG]   (writes ab_t1_{base,branch}_r<k>[_TAG].csv)
set -eu
base=$1 branch=$2 rounds=$3 tag=${4:+_$4}
here=$(dirname "$0")
for r in $(seq 1 "$rounds"); do
  for which in base branch; do
    if [ "$which" = base ]; then bin=$base; else bin=$branch; fi
    out="$here/ab_t1_${which}_r${r}${tag}.csv"
    OMP_NUM_THREADS=1 nice "$bin" dam-break-scaling --particles 20000 --solvers pa-amg \
      --reuse off,on --steps 20 --warmup 5 --threads 1 --csv "$out" >/dev/null
    echo "$out $(cut -d' ' -f1-3 /proc/loadavg)"
  done
done
