#!/usr/bin/env bash
# Two pamg-solve binaries on the seed, alternating in fresh processes, each after a pause of
# PAUSE seconds (cold memory, as bench/seed_cold_runs.sh): `--precond auto --solver auto` at
# 1 thread, the goal row's command. Per run: setup and solve wall and CPU, process user/sys,
# peak RSS, memory_bytes, iterations, residual, the md5 of x as a PETSc file (first 12 digits), load.
#   nice bench/seed_cold_ab.sh BASE_SOLVE BRANCH_SOLVE MATRIX OUT.csv [ROUNDS] [PAUSE]
set -euo pipefail
base=${1:?base pamg-solve}; branch=${2:?branch pamg-solve}; matrix=${3:?matrix}; out=${4:?csv}
rounds=${5:-5}; pause=${6:-4}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "round,binary,iterations,setup_s,setup_cpu_s,solve_s,solve_cpu_s,setup_plus_solve_s,cpu_user_s,cpu_sys_s,peak_rss_mb,memory_mb,relative_residual,x_md5,load1" > "$out"
for ((r = 1; r <= rounds; ++r)); do
  # ABBA: the order within a round alternates, so neither binary always follows the other.
  if ((r % 2)); then order="base branch"; else order="branch base"; fi
  for name in $order; do
    bin=$base; [[ $name == branch ]] && bin=$branch
    sleep "$pause"
    load=$(cut -d' ' -f1 /proc/loadavg)
    json=$(/usr/bin/time -f "%U %S" -o "$tmp/time" "$bin" --json --threads 1 --tol 1e-8 \
             --precond auto --solver auto -o "$tmp/x.petsc" "$matrix" | tail -1)
    md5=$(md5sum < "$tmp/x.petsc" | cut -c1-12)
    /usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[1]); u, s = sys.argv[2].split()[-2:]
print(sys.argv[3], sys.argv[4], d["iterations"], "%.4f" % d["setup_seconds"],
      "%.4f" % d["setup_cpu_seconds"], "%.4f" % d["solve_seconds"], "%.4f" % d["solve_cpu_seconds"],
      "%.4f" % (d["setup_seconds"] + d["solve_seconds"]), u, s, "%.1f" % (d["peak_rss_bytes"] / 1e6),
      "%.1f" % (d["memory_bytes"] / 1e6), "%.4e" % d["relative_residual"], sys.argv[5], sys.argv[6],
      sep=",")' "$json" "$(cat "$tmp/time")" "$r" "$name" "$md5" "$load" >> "$out"
    tail -1 "$out"
  done
done
