#!/usr/bin/env bash
# mem14: pamg-bench setup-profile (--solver auto --hand-over, 1 thread: the goal script's setup
# command), main's build (base) against the branch's in alternating processes, 4 s apart.
#   [THREADS=2] setup_profile_ab.sh OUT_CSV REPEATS "ORDER" ROWS
#     ORDER  builds in process order, e.g. "base branch branch base base branch branch base" (ABBA)
#     ROWS   setup: the whole setup per round (abba_setup_profile.csv: 2, ABBA x 5 in two runs)
#            phases: cycle_upper, galerkin, cycle_ranges, setup per round and level
#                    (warm_cycle_upper_ab.csv: 8, "base branch base branch"; at 2 threads,
#                    bound as issue12_goals.sh binds them: two_thread_cycle_upper_ab.csv: 3, the same)
set -euo pipefail
out=$1 repeats=$2 order=$3 rows=$4
base=${BASE_BUILD:-/work/main/build} branch=${BRANCH_BUILD:-/work/wt/mem14-s14/build}
threads=${THREADS:-1}
export OMP_NUM_THREADS=$threads
if ((threads > 1)); then export OMP_PROC_BIND=true OMP_PLACES=cores; fi
if [[ $rows == setup ]]; then
  echo "slot,build,setup_round,setup_s,setup_cpu_s,spmv_eq,cpu_spmv_eq,page_faults,load1" > "$out"
else
  echo "slot,build,round,phase,level,cpu_ms,page_faults" > "$out"
fi
tmp=$(mktemp)
i=0
for b in $order; do
  i=$((i + 1)); dir=$base; [[ $b == branch ]] && dir=$branch
  sleep 4
  "$dir/bench/pamg-bench" setup-profile --matrix "${SEED_MATRIX:-/tmp/pamg_seed_1e6.petsc}" \
    --matrix-name mps2d-seed --problems '' --threads "$threads" --repeats "$repeats" --solver auto \
    --hand-over --csv "$tmp" > /dev/null
  /usr/bin/python3 - "$i,$b" "$tmp" "$rows" >> "$out" <<'PY'
import csv, sys
head, path, rows = sys.argv[1:]
for r in csv.DictReader(l for l in open(path) if not l.startswith("#")):
    if rows == "setup" and r["phase"] == "setup":
        print(head, r["round"], r["seconds"], r["cpu_s"], r["spmv_equivalents"],
              r["cpu_spmv_equivalents"], r["page_faults"], r["load1"], sep=",")
    elif rows != "setup" and r["phase"] in ("cycle_upper", "setup", "cycle_ranges", "galerkin"):
        print(head, r["round"], r["phase"], r["level"], "%.3f" % (1e3 * float(r["cpu_s"])),
              r["page_faults"], sep=",")
PY
done
rm -f "$tmp"
