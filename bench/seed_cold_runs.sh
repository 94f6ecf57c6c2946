#!/usr/bin/env bash
# The seed's problem (issue 12's headline) with every pamg-solve process started on "cold"
# memory: a pause of PAUSE seconds (default 4) before each run. On this project's VMs the
# kernel hands memory freed in the last ~2 s back out without cost, while memory that has been
# reported back to the host costs ~1.5 ms per MB on first touch (huge pages; ~3.6 ms with 4 KB
# pages): a run that follows a large process back to back saves up to ~0.5 s of system time
# (docs/history/solver-log.md, "Setup, sixth round"). Rounds alternate the configurations.
#   nice bench/seed_cold_runs.sh MATRIX OUT.csv [ROUNDS] [PAUSE]     (pamg-solve from ./build)
set -euo pipefail
matrix=${1:?matrix}; out=${2:?csv}; rounds=${3:-3}; pause=${4:-4}
solve=${SOLVE:-build/amg/tools/pamg-solve}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "round,config,pause_s,iterations,setup_s,setup_cpu_s,solve_s,cpu_user_s,cpu_sys_s,relative_residual,load1" > "$out"
for ((r = 1; r <= rounds; ++r)); do
  for cfg in "pa-amg:--precond pa-amg" "pa-amg-auto:--precond auto --solver auto" \
             "boomeramg:--precond boomeramg"; do
    name=${cfg%%:*}; args=${cfg#*:}
    sleep "$pause"
    timef=$(mktemp)
    # shellcheck disable=SC2086
    json=$(OMP_NUM_THREADS=1 /usr/bin/time -f "%U %S" -o "$timef" "$solve" --json --threads 1 \
             --tol 1e-8 $args "$matrix" | tail -1)
    /usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[1]); u, s = sys.argv[2].split()[-2:]
print(sys.argv[3], sys.argv[4], sys.argv[5], d["iterations"], "%.4f" % d["setup_seconds"],
      "%.4f" % d.get("setup_cpu_seconds", float("nan")), "%.4f" % d["solve_seconds"], u, s,
      "%.3e" % d["relative_residual"], sys.argv[6], sep=",")' \
      "$json" "$(cat "$timef")" "$r" "$name" "$pause" "$(cut -d' ' -f1 /proc/loadavg)" >> "$out"
    rm -f "$timef"
    tail -1 "$out"
  done
done
