#!/usr/bin/env bash
# Issue 12's four closing-note measurements in one run, at 1 and 2 threads (2 threads bound:
# OMP_PROC_BIND=true OMP_PLACES=cores), back to back:
#   seed    the seed's problem (pamg-gen mps-poisson2d --jitter 0.3 --radius 2.1) with
#           pamg-solve: PA-AMG/BiCGSTAB (the default before session 11) and PA-AMG with --precond auto --solver
#           auto (the default since) against BoomerAMG/BiCGSTAB (goal >= 2x at 1 thread)
#   suite   pamg-bench suite: PA-AMG (BiCGSTAB and auto) against the faster BoomerAMG mode
#           (BiCGSTAB or PCG), geometric mean >= 1.5x, no family below 0.8x
#   setup   pamg-bench setup-profile on the seed's matrix: setup in fine SpMV-equivalents (<= 15),
#           under BiCGSTAB (plain pairing) and under the default auto (quality pairing, matrix handed over)
#           and the 2-thread setup speed-up (>= 1.6x)
#   dam     pamg-bench dam-break-scaling, PA-AMG with ppe.reuse off and on: us per
#           particle-step and the setup share of the PPE (goal: halved by the reuse)
# Every solve is judged on the true residual ||b - A x|| / ||b|| recomputed from the returned x
# (pamg-solve's relative_residual, the suite's relative_residual, the dam break's PPE reports).
# Writes under --out: issue12_seed.csv, issue12_suite_t{1,2}.csv, issue12_setup_t{1,2}.csv,
# issue12_setup_auto_t{1,2}.csv, issue12_dam_break_t{1,2}.csv, and the summary issue12_goals.csv (scripts/issue12_goals.py).
# The seed's matrix is generated once into /tmp (or $SEED_MATRIX) and reused by later runs.
# The full size takes long (10^6 rows, 12 suite families at 10^5): run it on a quiet machine.
#
#   nice bench/issue12_goals.sh [--quick | --medium] [--out DIR] [--build DIR] [--rounds N]
#                               [--pause S]
#                               [--gen EXE --solve EXE --bench EXE]
#   /usr/bin/python3 scripts/issue12_goals_table.py bench/results/issue12_goals.csv
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
size=full
out=""
build="$root/build"
rounds=""
pause=""
gen="" solve="" bench=""

usage() { sed -n '/^#   nice/,/^#   \/usr/p' "${BASH_SOURCE[0]}" | sed 's/^# *//'; }
while (($#)); do
  case $1 in
    --quick) size=quick ;;
    --medium) size=medium ;;
    --out) out=${2:?--out needs a directory}; shift ;;
    --build) build=${2:?--build needs a directory}; shift ;;
    --rounds) rounds=${2:?--rounds needs a count}; shift ;;
    # Seconds of pause before each seed run: these VMs hand memory freed in the last ~2 s back
    # without cost, so a run right after a large process pays less for its memory than one
    # after a pause (up to 0.5 s of system time at 10^6; docs/history/solver-log.md,
    # "Setup, sixth round").
    --pause) pause=${2:?--pause needs seconds}; shift ;;
    # The executables themselves (CTest passes them), else the build directory's.
    --gen) gen=${2:?--gen needs a path}; shift ;;
    --solve) solve=${2:?--solve needs a path}; shift ;;
    --bench) bench=${2:?--bench needs a path}; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "issue12_goals: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
  shift
done

# Sizes: full is the issue's (10^6 seed, 10^5 suite, the documented 2x10^4-particle dam break);
# quick only checks that every step runs and the summary is written (a smoke test).
case $size in
  full) seed_n=1000000 suite_n=100000 dam_n=20000 dam_steps=20 dam_warmup=5 def_rounds=3 def_pause=4 ;;
  medium) seed_n=100000 suite_n=10000 dam_n=5000 dam_steps=10 dam_warmup=5 def_rounds=1 def_pause=4 ;;
  quick) seed_n=3000 suite_n=1500 dam_n=800 dam_steps=2 dam_warmup=2 def_rounds=1 def_pause=0 ;;
esac
rounds=${rounds:-$def_rounds}
pause=${pause:-$def_pause}
[[ $pause =~ ^[0-9]+$ ]] || { echo "issue12_goals: --pause must be whole seconds, got '$pause'" >&2; exit 2; }
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "issue12_goals: --rounds must be a positive integer, got '$rounds'" >&2; exit 2; }
if [[ -z $out ]]; then
  # The quick run must not overwrite the committed results.
  if [[ $size == full ]]; then out="$root/bench/results"; else out="${TMPDIR:-/tmp}/issue12_goals_$size"; fi
fi
mkdir -p "$out"

gen=${gen:-$build/particles/tools/pamg-gen}
solve=${solve:-$build/amg/tools/pamg-solve}
bench=${bench:-$build/bench/pamg-bench}
for exe in "$gen" "$solve" "$bench"; do
  [[ -x $exe ]] || { echo "issue12_goals: $exe is missing; build pamg-gen pamg-solve pamg-bench in $build" >&2; exit 1; }
done
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

commit=$(git -C "$root" rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
git -C "$root" diff --quiet HEAD 2>/dev/null || commit+="-dirty"
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
started=$(date -u +%Y-%m-%dT%H:%M:%SZ)
tol=1e-8

# One thread unbound; two threads bound to the two cores (else both can sit on one core).
with_threads() {
  local t=$1; shift
  if ((t > 1)); then
    OMP_NUM_THREADS=$t OMP_PROC_BIND=true OMP_PLACES=cores "$@"
  else
    OMP_NUM_THREADS=$t "$@"
  fi
}

# A driver that reports failed solves exits 1; that is a result (the CSV says which), not an
# error of this script. A missing CSV is.
run_driver() {
  local csv=$1; shift
  local rc=0
  "$@" || rc=$?
  [[ -s $csv ]] || { echo "issue12_goals: '$*' exited $rc and wrote no $csv" >&2; exit 1; }
  ((rc == 0)) || echo "issue12_goals: note: exit $rc, failed solves are in $csv" >&2
}

# The matrix (160 MB at 10^6) goes to /tmp, not to the results.
seed_matrix=${SEED_MATRIX:-${TMPDIR:-/tmp}/issue12_seed_${seed_n}.petsc}
if [[ ! -s $seed_matrix ]]; then  # written under a temporary name: a killed run leaves no half file
  "$gen" mps-poisson2d --particles "$seed_n" --jitter 0.3 --radius 2.1 --output "$seed_matrix.$$.petsc"
  mv "$seed_matrix.$$.petsc" "$seed_matrix"
fi

seed_csv="$out/issue12_seed.csv"
{
  echo "# issue12_goals: seed, pamg-solve --json (x0 = 0, b = 1, tol $tol) on pamg-gen mps-poisson2d --particles $seed_n --jitter 0.3 --radius 2.1"
  echo "# commit: $commit"
  echo "# relative_residual: ||b - A x|| / ||b|| recomputed by pamg-solve from x; ok = relative_residual <= tol"
  echo "# cpu_s: the process's user + system seconds (/usr/bin/time): the matrix read and BoomerAMG's MPI start-up included"
  echo "# pause: $pause s before each run (memory freed by the previous process is not reused for free)"
  echo "round,config,threads,iterations,setup_s,solve_s,total_s,cpu_s,relative_residual,reason,ok,load1"
} > "$seed_csv"

# pamg-solve's JSON and the process CPU time as one CSV row.
seed_run() {
  local round=$1 name=$2 t=$3; shift 3
  local json timef rc=0
  sleep "$pause"  # every process starts on memory the host has taken back, as after a pause
  timef=$(mktemp)
  json=$(with_threads "$t" /usr/bin/time -f "%U %S" -o "$timef" "$solve" --json --threads "$t" \
           --tol "$tol" "$@" "$seed_matrix") || rc=$?
  /usr/bin/python3 - "$round,$name,$t" "$json" "$(cat "$timef")" "$tol" "$(cut -d' ' -f1 /proc/loadavg)" "$rc" >> "$seed_csv" <<'EOF'
import json, sys
head, text, cpu, tol, load, rc = sys.argv[1:]
try:
    d = json.loads(text.strip().splitlines()[-1])
except (ValueError, IndexError):
    sys.exit(f"issue12_goals: pamg-solve ({head}) exited {rc} without a JSON report")
rel = d["relative_residual"]
ok = rel is not None and rel <= float(tol)
user, system = (float(v) for v in cpu.split()[-2:])
print(head, d["iterations"], "%.4f" % d["setup_seconds"], "%.4f" % d["solve_seconds"],
      "%.4f" % (d["setup_seconds"] + d["solve_seconds"]), "%.3f" % (user + system),
      "%.3e" % (rel if rel is not None else float("nan")), d["reason"], int(ok), load, sep=",")
EOF
  rm -f "$timef"
}

for t in 1 2; do
  echo "== issue12_goals ($size): $t thread(s), load $(cut -d' ' -f1 /proc/loadavg)" >&2
  # 1. The seed's problem: rounds alternate the configurations (a shared machine drifts).
  for ((r = 1; r <= rounds; ++r)); do
    seed_run "$r" pa-amg "$t" --precond pa-amg --solver bicgstab  # the default before session 11
    seed_run "$r" pa-amg-auto "$t" --precond auto --solver auto
    seed_run "$r" boomeramg "$t" --precond boomeramg
  done
  # 2. The suite (all families): PA-AMG as pamg-solve runs it and as auto picks it.
  csv="$out/issue12_suite_t$t.csv"
  run_driver "$csv" with_threads "$t" "$bench" suite --sizes "$suite_n" --repeats "$rounds" \
    --solvers pa-amg,pa-amg-auto,boomeramg,boomeramg-pcg --tol "$tol" --commit "$commit" --csv "$csv"
  # 3. The setup in fine-level SpMV-equivalents, on the seed's matrix.
  csv="$out/issue12_setup_t$t.csv"
  run_driver "$csv" with_threads "$t" "$bench" setup-profile --matrix "$seed_matrix" \
    --matrix-name mps2d-seed --problems '' --threads "$t" --repeats "$rounds" --commit "$commit" \
    --csv "$csv"
  # 3b. The same under the library default (auto: quality pairing), the matrix handed over as
  #     pamg-solve hands it (no copy phase).
  csv="$out/issue12_setup_auto_t$t.csv"
  run_driver "$csv" with_threads "$t" "$bench" setup-profile --matrix "$seed_matrix" \
    --matrix-name mps2d-seed --problems '' --threads "$t" --repeats "$rounds" --commit "$commit" \
    --solver auto --hand-over --csv "$csv"
  # 4. The dam break with a full setup every step against the reuse.
  csv="$out/issue12_dam_break_t$t.csv"
  run_driver "$csv" with_threads "$t" "$bench" dam-break-scaling --particles "$dam_n" \
    --solvers pa-amg --reuse off,on --steps "$dam_steps" --warmup "$dam_warmup" --threads "$t" \
    --commit "$commit" --csv "$csv"
done

load_after=$(cut -d' ' -f1-3 /proc/loadavg)
/usr/bin/python3 "$root/scripts/issue12_goals.py" --dir "$out" --size "$size" --commit "$commit" \
  --load-before "$load_before" --load-after "$load_after" --started "$started" \
  --seed-rows "$seed_n" --suite-rows "$suite_n" --dam-particles "$dam_n" \
  --csv "$out/issue12_goals.csv"
