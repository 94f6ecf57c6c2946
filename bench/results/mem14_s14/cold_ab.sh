#!/usr/bin/env bash
# mem14 (session 14): main's binaries against the branch's in cold processes, alternating.
#   cold_ab.sh BASE_BUILD BRANCH_BUILD OUT_DIR [ROUNDS] [PAUSE_S]
# Per round and build, after PAUSE_S seconds of sleep (memory freed by the last process is then
# no longer free to reuse on these VMs; issue12_goals.sh --pause):
#   1. pamg-solve --precond auto --solver auto on the seed at 1 thread, x written and hashed
#      (md5 of the PETSc file: bitwise the same solution), /usr/bin/time's user, system,
#      wall and minor faults of the whole process;
#   2. the goal script's setup command (pamg-bench setup-profile --solver auto --hand-over,
#      1 thread, 2 rounds in one process: round 0 is the process's first setup).
set -euo pipefail
base=$1 branch=$2 out=$3 rounds=${4:-5} pause=${5:-4}
matrix=${SEED_MATRIX:-/tmp/pamg_seed_1e6.petsc}
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$out"
solve_csv=$out/cold_solve_ab.csv setup_csv=$out/cold_setup_profile_ab.csv
echo "round,build,iterations,setup_s,setup_cpu_s,solve_s,user_s,sys_s,wall_s,minor_faults,peak_rss_mb,relative_residual,x_md5,load1" > "$solve_csv"
echo "round,build,setup_round,setup_s,setup_cpu_s,spmv_eq,cpu_spmv_eq,page_faults,load1" > "$setup_csv"
tmp=$(mktemp -d)
for ((r = 1; r <= rounds; ++r)); do
  for b in base branch; do
    dir=$base; [[ $b == branch ]] && dir=$branch
    sleep "$pause"
    json=$(/usr/bin/time -f "%U %S %e %R" -o "$tmp/time" "$dir/amg/tools/pamg-solve" --json --threads 1 \
             --precond auto --solver auto -o "$tmp/x.petsc" "$matrix")
    md5=$(md5sum < "$tmp/x.petsc" | cut -c1-12)
    /usr/bin/python3 - "$r,$b" "$json" "$(cat "$tmp/time")" "$md5" "$(cut -d' ' -f1 /proc/loadavg)" >> "$solve_csv" <<'PY'
import json, sys
head, text, tm, md5, load = sys.argv[1:]
d = json.loads(text.strip().splitlines()[-1])
u, s, e, f = tm.split()[-4:]
print(head, d["iterations"], "%.4f" % d["setup_seconds"], "%.4f" % d["setup_cpu_seconds"],
      "%.4f" % d["solve_seconds"], u, s, e, f, "%.1f" % (d["peak_rss_bytes"] / 1e6),
      "%.6e" % d["relative_residual"], md5, load, sep=",")
PY
    sleep "$pause"
    "$dir/bench/pamg-bench" setup-profile --matrix "$matrix" --matrix-name mps2d-seed --problems '' \
      --threads 1 --repeats 2 --solver auto --hand-over --csv "$tmp/sp.csv" > /dev/null
    /usr/bin/python3 - "$r,$b" "$tmp/sp.csv" >> "$setup_csv" <<'PY'
import csv, sys
head, path = sys.argv[1:]
rows = [r for r in csv.DictReader(l for l in open(path) if not l.startswith("#")) if r["phase"] == "setup"]
for r in rows:
    print(head, r["round"], r["seconds"], r["cpu_s"], r["spmv_equivalents"], r["cpu_spmv_equivalents"],
          r["page_faults"], r["load1"], sep=",")
PY
    cp "$tmp/sp.csv" "$out/setup_profile_${b}_r$r.csv"
  done
done
rm -rf "$tmp"
