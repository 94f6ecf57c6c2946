#!/usr/bin/env bash
# main's and the branch's pamg-bench suite alternating (10^5, auto and BiCGSTAB, 3 repeats each).
set -euo pipefail
M=/work/main/build-merge/bench/pamg-bench B=/work/wt/exit16-s16/build/bench/pamg-bench
for r in 1 2 3; do
  for b in branch main; do
    exe=$M; [[ $b == branch ]] && exe=$B
    OMP_NUM_THREADS=1 nice $exe suite --sizes 100000 --solvers pa-amg-auto,pa-amg --repeats 3 --csv /tmp/exit16/suite_${b}_r$r.csv > /dev/null 2>&1
  done
done
