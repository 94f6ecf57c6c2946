#!/usr/bin/env bash
# Two builds of pamg-solve on the seed's 10^6 problem, with BoomerAMG in the same run: rounds
# that alternate base, branch and BoomerAMG (a shared machine drifts), 1 thread, each a fresh
# process judged on the residual pamg-solve recomputes from x. cpu_s is the process's user +
# system time (/usr/bin/time: the matrix read and BoomerAMG's MPI start-up included), the
# measure that a loaded machine inflates least at 1 thread.
#
#   scripts/seed_ab.sh BASE_PAMG_SOLVE BRANCH_PAMG_SOLVE OUT_CSV [ROUNDS] [MATRIX]
set -euo pipefail
base=$1 branch=$2 out=$3 rounds=${4:-3}
matrix=${5:-/tmp/pamg_seed_1e6.petsc}
[[ -x $base && -x $branch && -s $matrix ]] || { echo "seed_ab: need two pamg-solve binaries and $matrix" >&2; exit 1; }
# name|binary|pamg-solve options
configs=(
  "base-pa-amg|$base|--precond pa-amg"
  "branch-pa-amg|$branch|--precond pa-amg"
  "boomeramg|$branch|--precond boomeramg"
  "base-pa-amg-auto|$base|--precond auto --solver auto"
  "branch-pa-amg-auto|$branch|--precond auto --solver auto"
)
echo "# seed_ab: $matrix, 1 thread, tol 1e-8, b = 1; load at start $(cut -d' ' -f1 /proc/loadavg)" > "$out"
echo "round,config,iterations,setup_s,solve_s,total_s,cpu_s,relative_residual,reason,load1" >> "$out"
timef=$(mktemp)
for ((r = 1; r <= rounds; ++r)); do
  for c in "${configs[@]}"; do
    IFS='|' read -r name exe opts <<< "$c"
    # shellcheck disable=SC2086
    json=$(OMP_NUM_THREADS=1 /usr/bin/time -f "%U %S" -o "$timef" "$exe" --json --threads 1 $opts "$matrix")
    /usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[2].strip().splitlines()[-1])
u, s = (float(v) for v in sys.argv[3].split()[-2:])
print(sys.argv[1], d["iterations"], "%.3f" % d["setup_seconds"], "%.3f" % d["solve_seconds"],
      "%.3f" % (d["setup_seconds"] + d["solve_seconds"]), "%.2f" % (u + s),
      "%.3e" % d["relative_residual"], d["reason"], sys.argv[4], sep=",")' "$r,$name" "$json" "$(cat "$timef")" "$(cut -d' ' -f1 /proc/loadavg)" >> "$out"
  done
done
rm -f "$timef"
