#!/usr/bin/env bash
# Alternating fresh pamg-solve processes on the seed, 1 thread, each config once a round:
#   solve_ab.sh OUT_CSV ROUNDS "name|binary|options" ...
# cpu_s = user + system of the process (/usr/bin/time; the read included); setup_cpu_s and
# solve_cpu_s are pamg-solve's own (--json); wall_s = setup +
# solve seconds from --json (the goal row's wall); a 3 s pause before each run (these VMs take
# back memory freed in the last ~2 s, issue12_goals.sh).
set -euo pipefail
out=$1 rounds=$2; shift 2
matrix=${MATRIX:-/tmp/pamg_seed_1e6.petsc}
echo "round,config,iterations,setup_s,solve_s,wall_s,setup_cpu_s,solve_cpu_s,cpu_s,user_s,sys_s,relative_residual,peak_rss_mb,load1" > "$out"
timef=$(mktemp)
for ((r = 1; r <= rounds; ++r)); do
  for c in "$@"; do
    IFS='|' read -r name exe opts <<< "$c"
    sleep 3
    # shellcheck disable=SC2086
    json=$(OMP_NUM_THREADS=1 nice /usr/bin/time -f "%U %S" -o "$timef" "$exe" --json --threads 1 $opts "$matrix")
    /usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[2].strip().splitlines()[-1])
u, s = (float(v) for v in sys.argv[3].split()[-2:])
print(sys.argv[1], d["iterations"], "%.3f" % d["setup_seconds"], "%.3f" % d["solve_seconds"],
      "%.3f" % (d["setup_seconds"] + d["solve_seconds"]), "%.3f" % d["setup_cpu_seconds"],
      "%.3f" % d["solve_cpu_seconds"], "%.2f" % (u + s), "%.2f" % u, "%.2f" % s,
      repr(d["relative_residual"]), "%.0f" % (d["peak_rss_bytes"] / 1e6), sys.argv[4], sep=",")' \
      "$r,$name" "$json" "$(cat "$timef")" "$(cut -d' ' -f1 /proc/loadavg)" >> "$out"
  done
done
rm -f "$timef"
