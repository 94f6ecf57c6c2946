#!/usr/bin/env bash
# Main's pamg-solve and the branch's alternating in fresh processes on the seed, `auto`
# (--precond auto --solver auto), N threads: setup and solve CPU (the JSON's), their walls, the
# process CPU (/usr/bin/time: read included), iterations, the residual in full digits and a hash
# of the returned x (-o), which shows bitwise equal solutions.
#   solve_ab.sh BASE BRANCH OUT.csv ROUNDS THREADS
set -euo pipefail
base=$1 branch=$2 out=$3 rounds=${4:-4} threads=${5:-1}
m=/tmp/pamg_seed_1e6.petsc
echo "round,build,threads,iterations,relative_residual,setup_s,solve_s,setup_cpu_s,solve_cpu_s,process_cpu_s,x_sha256,load1" > "$out"
timef=$(mktemp)
for ((r = 1; r <= rounds; ++r)); do
  for pair in "base|$base" "branch|$branch"; do
    IFS='|' read -r name exe <<< "$pair"
    x=$(mktemp --suffix=.petsc)
    json=$(OMP_NUM_THREADS=$threads /usr/bin/time -f "%U %S" -o "$timef" nice "$exe" --json --threads "$threads" --precond auto --solver auto -o "$x" "$m" | tail -1)
    /usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[2])
u, s = (float(v) for v in sys.argv[5].split()[-2:])
print(sys.argv[1], d["iterations"], repr(d["relative_residual"]), "%.3f" % d["setup_seconds"],
      "%.3f" % d["solve_seconds"], "%.3f" % d["setup_cpu_seconds"], "%.3f" % d["solve_cpu_seconds"],
      "%.2f" % (u + s), sys.argv[3], sys.argv[4], sep=",")' \
      "$r,$name,$threads" "$json" "$(sha256sum "$x" | cut -c1-16)" "$(cut -d' ' -f1 /proc/loadavg)" "$(cat "$timef")" >> "$out"
    rm -f "$x"
  done
done
rm -f "$timef"
