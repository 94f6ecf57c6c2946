#!/usr/bin/env bash
# Alternating fresh pamg-solve processes on the seed (1 thread, auto), solve16's script with the
# order as an argument: "main" runs main's binary first in each round, "branch" the branch's.
# Solve wall and CPU from --json, md5 of the returned x, load at the time.
#   solve_ab.sh MAIN BRANCH OUT_CSV ROUNDS ORDER [label]
set -euo pipefail
main=$1 branch=$2 out=$3 rounds=$4 order=$5 label=${6:-}
m=/tmp/pamg_seed_1e6.petsc
[[ -s $out ]] || echo "label,round,build,position,iterations,setup_s,solve_s,solve_cpu_s,relative_residual,x_md5,load1" > "$out"
x=$(mktemp --suffix=.petsc)
builds="main branch"; [[ $order == branch ]] && builds="branch main"
for ((r = 1; r <= rounds; ++r)); do
  pos=0
  for b in $builds; do
    pos=$((pos + 1))
    exe=$main; [[ $b == branch ]] && exe=$branch
    j=$(OMP_NUM_THREADS=1 nice "$exe" --json --threads 1 "$m" -o "$x" | tail -1)
    h=$(md5sum < "$x" | cut -c1-12)
    /usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[2])
print(sys.argv[1], d["iterations"], "%.4f" % d["setup_seconds"], "%.4f" % d["solve_seconds"],
      "%.4f" % d["solve_cpu_seconds"], "%.6e" % d["relative_residual"], sys.argv[3], sys.argv[4], sep=",")' \
      "$label,$r,$b,$pos" "$j" "$h" "$(cut -d' ' -f1 /proc/loadavg)" >> "$out"
  done
done
rm -f "$x"
