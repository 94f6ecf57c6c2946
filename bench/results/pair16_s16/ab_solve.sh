#!/usr/bin/env bash
# pamg-solve --precond auto --solver auto on the seed, 1 thread, two builds in alternating fresh
# processes, the order swapped every round (the first process after a pause, or after another
# large process, pays for fresh pages: scripts/seed_ab.sh always runs base after BoomerAMG).
#   bench/results/pair16_s16/ab_solve.sh BASE_PAMG_SOLVE BRANCH_PAMG_SOLVE OUT_CSV [ROUNDS]
set -euo pipefail
base=$1 branch=$2 out=$3 rounds=${4:-6}
matrix=${MATRIX:-/tmp/pamg_seed_1e6.petsc}
echo "round,side,iterations,setup_s,solve_s,cpu_s,relative_residual,load1" > "$out"
timef=$(mktemp)
for ((r = 1; r <= rounds; ++r)); do
  order="base branch"
  ((r % 2 == 0)) && order="branch base"
  for side in $order; do
    exe=$base
    [[ $side == branch ]] && exe=$branch
    json=$(OMP_NUM_THREADS=1 /usr/bin/time -f "%U %S" -o "$timef" nice "$exe" --json --threads 1 \
      --precond auto --solver auto "$matrix" | tail -1)
    /usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[2])
u, s = (float(v) for v in sys.argv[3].split()[-2:])
print(sys.argv[1], d["iterations"], "%.3f" % d["setup_seconds"], "%.3f" % d["solve_seconds"],
      "%.2f" % (u + s), "%.4e" % d["relative_residual"], sys.argv[4], sep=",")' \
      "$r,$side" "$json" "$(cat "$timef")" "$(cut -d' ' -f1 /proc/loadavg)" >> "$out"
  done
done
rm -f "$timef"
