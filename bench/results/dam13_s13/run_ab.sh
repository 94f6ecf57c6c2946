#!/bin/sh
# Main's pamg-bench and the branch's alternating, one process each, on the dam break's goal row
# (bench/issue12_goals.sh's: 2x10^4 fluid particles, PA-AMG, reuse off and on, 20 steps).
# usage: run_ab.sh BASE_BIN BRANCH_BIN WARMUP THREADS ROUNDS [TAG]
# writes ab_w<WARMUP>_t<THREADS>_{base,branch}_r<k>[_TAG].csv here; summarise.py reads them.
set -eu
base=$1 branch=$2 warmup=$3 threads=$4 rounds=$5 tag=${6:+_$6}
here=$(dirname "$0")
for r in $(seq 1 "$rounds"); do
  for which in base branch; do
    if [ "$which" = base ]; then bin=$base; else bin=$branch; fi
    out="$here/ab_w${warmup}_t${threads}_${which}_r${r}${tag}.csv"
    OMP_NUM_THREADS=$threads nice "$bin" dam-break-scaling --particles 20000 --solvers pa-amg \
      --reuse off,on --steps 20 --warmup "$warmup" --threads "$threads" --csv "$out" >/dev/null
    echo "$out $(cut -d' ' -f1-3 /proc/loadavg)"
  done
done
