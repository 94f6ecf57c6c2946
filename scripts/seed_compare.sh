#!/usr/bin/env bash
# The seed's 10^6 problem against BoomerAMG, as docs/history/solver-log.md ("Against BoomerAMG")
# reports it:
# rounds that alternate the configurations (a shared machine drifts), each judged on the
# residual that pamg-solve recomputes from the returned x. Best of the rounds is the reader's
# choice; every run is kept in the CSV.
#
#   scripts/seed_compare.sh [BUILD_DIR] [OUT_CSV] [ROUNDS]
set -euo pipefail
build=${1:-build}
out=${2:-bench/results/seed_1e6_t1_t2.csv}
rounds=${3:-3}
solve="$build/amg/tools/pamg-solve"
gen="$build/particles/tools/pamg-gen"
matrix=${SEED_MATRIX:-/tmp/pamg_seed_1e6.petsc}
[[ -x $solve && -x $gen ]] || { echo "seed_compare: build $build first (pamg-solve, pamg-gen)" >&2; exit 1; }
if [[ ! -s $matrix ]]; then
  "$gen" mps-poisson2d --particles 1000000 --jitter 0.3 --radius 2.1 --output "$matrix"
fi

# name|threads|pamg-solve options
configs=(
  "pa-amg|1|--precond pa-amg"
  "pa-amg-auto|1|--precond auto --solver auto"
  "boomeramg|1|--precond boomeramg"
  "pa-amg|2|--precond pa-amg"
  "pa-amg-auto|2|--precond auto --solver auto"
)

echo "round,config,threads,iterations,setup_s,solve_s,total_s,true_rel_residual,reason" > "$out"
for ((r = 1; r <= rounds; ++r)); do
  for c in "${configs[@]}"; do
    IFS='|' read -r name threads opts <<< "$c"
    # shellcheck disable=SC2086
    json=$(OMP_NUM_THREADS=$threads "$solve" --json --threads "$threads" $opts "$matrix")
    # relative_residual is ||b - A x|| / ||b|| recomputed by pamg-solve from the returned x.
    /usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[2])
total = d["setup_seconds"] + d["solve_seconds"]
print(sys.argv[1], d["iterations"], "%.3f" % d["setup_seconds"], "%.3f" % d["solve_seconds"],
      "%.3f" % total, "%.2e" % d["relative_residual"], d["reason"], sep=",")' "$r,$name,$threads" "$json" |
      tee -a "$out"
  done
done
