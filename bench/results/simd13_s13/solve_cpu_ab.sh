#!/usr/bin/env bash
# Main's pamg-solve and the branch's alternating in fresh processes on the seed, `auto`, N
# threads: the JSON's solve_cpu_seconds (process CPU of the solve alone) and setup_seconds,
# the iterations and the residual in full digits, and a hash of the returned x (-o), which
# shows bitwise equal solutions.
#   solve_cpu_ab.sh BASE BRANCH OUT.csv ROUNDS THREADS
set -euo pipefail
base=$1 branch=$2 out=$3 rounds=${4:-4} threads=${5:-1}
m=/tmp/pamg_seed_1e6.petsc
echo "round,build,threads,iterations,relative_residual,setup_s,solve_s,solve_cpu_s,x_sha256,load1" > "$out"
for ((r = 1; r <= rounds; ++r)); do
  for pair in "base|$base" "branch|$branch"; do
    IFS='|' read -r name exe <<< "$pair"
    x=$(mktemp --suffix=.petsc)
    json=$(OMP_NUM_THREADS=$threads nice "$exe" --json --threads "$threads" --precond auto --solver auto -o "$x" "$m" | tail -1)
    /usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[2])
print(sys.argv[1], d["iterations"], repr(d["relative_residual"]), "%.3f" % d["setup_seconds"],
      "%.3f" % d["solve_seconds"], "%.3f" % d["solve_cpu_seconds"], sys.argv[3], sys.argv[4], sep=",")' \
      "$r,$name,$threads" "$json" "$(sha256sum "$x" | cut -c1-16)" "$(cut -d' ' -f1 /proc/loadavg)" >> "$out"
    rm -f "$x"
  done
done
