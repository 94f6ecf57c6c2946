#!/usr/bin/env bash
# The goal row of bench/issue12_goals.sh ("dam") alone, one process per file, rounds alternating
# 1 and 2 threads (2 bound, as the goal script): BENCH OUTDIR ROUNDS.
set -euo pipefail
bench=$1 out=$2 rounds=${3:-3}
mkdir -p "$out"
for r in $(seq 1 "$rounds"); do
  for t in 1 2; do
    env_t=(OMP_NUM_THREADS=$t)
    ((t > 1)) && env_t+=(OMP_PROC_BIND=true OMP_PLACES=cores)
    env "${env_t[@]}" nice "$bench" dam-break-scaling --particles 20000 --solvers pa-amg \
      --reuse off,on --steps 20 --warmup 5 --threads "$t" --csv "$out/goal_t${t}_r$r.csv" > /dev/null
  done
done
