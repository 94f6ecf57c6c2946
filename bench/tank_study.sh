#!/bin/sh
# The tank's size study (docs/history/tank-log.md, "The 2×10⁵ study"), one heavy job at a time:
#   1. the moving run at each size for STEPS steps, 2 threads bound (scripts/tank_study_run.py);
#   2. at DUMP_SIZE, a second run that dumps the systems of steps 2 and 4 (--dump-systems 2 4) to
#      SCRATCH (at 2×10⁵ it stops itself at step 4, whose pressure solve does not converge, after
#      the dump), and scripts/tank_study_solvers.py (tank_compare_solvers.py with a fast reader)
#      on them: PA-AMG, BoomerAMG, none; 1 thread; step 2 with --repeat 2, step 4 once with
#      --max-iter 300 (its PA-AMG solve runs to the cap). viscous_y and viscous_z are deleted
#      first: with no-slip walls they are viscous_x's matrix (`cmp`), only the right-hand side
#      differs (the run sets the matrix up once);
#   3. the table (CSV) and the chart.
# The matrices (~2.2 GB a step at 2×10⁵ without y and z) stay in SCRATCH and are deleted at the end.
# usage: bench/tank_study.sh [RESULTS_DIR] [SCRATCH] [STEPS] [SIZES] [DUMP_SIZE] [CHART.png]
set -eu
RES=${1:-bench/results/tank/study}
SCRATCH=${2:-/tmp/tank_study}
STEPS=${3:-6}
SIZES=${4:-8500,30000,80000,200000}
DUMP=${5:-200000}
CHART=${6:-docs/tank_study.png}
BIN=build/mps_app/pamg-mps
mkdir -p "$RES/solvers" "$SCRATCH"

/usr/bin/python3 scripts/tank_study_run.py "$SCRATCH/runs" --steps "$STEPS" --sizes "$SIZES" --threads 2 --bin "$BIN"

spr=$(/usr/bin/python3 -c "import sys; sys.path.insert(0, 'scripts'); import tank_study_run as t; print(t.steps_per_revolution($DUMP))")
rev=$(/usr/bin/python3 -c "print(3.5 / $spr)")  # ceil(rev * spr) = 4 steps
d="$SCRATCH/dump/p$DUMP"
OMP_NUM_THREADS=2 OMP_PROC_BIND=true OMP_PLACES=cores nice -n 10 "$BIN" tank --particles "$DUMP" --revolutions "$rev" \
  --dump-systems 2 4 --out "$d" --threads 2 --no-plot -q || echo "the dump run stopped: $?"
for k in 2 4; do
  for c in y z; do
    cmp "$d/systems/step_${k}_viscous_x.mtx" "$d/systems/step_${k}_viscous_$c.mtx"
    rm -f "$d/systems/step_${k}_viscous_$c.mtx" "$d/systems/step_${k}_viscous_${c}_rhs.mtx"
  done
done
nice -n 10 /usr/bin/python3 scripts/tank_study_solvers.py "$d/systems" --steps 2 --repeat 2 --threads 1 --max-iter 1000 \
  --csv "$RES/solvers/p${DUMP}_step2.csv" | tee "$RES/solvers/p${DUMP}_step2.md"
nice -n 10 /usr/bin/python3 scripts/tank_study_solvers.py "$d/systems" --steps 4 --repeat 1 --threads 1 --max-iter 300 \
  --csv "$RES/solvers/p${DUMP}_step4.csv" | tee "$RES/solvers/p${DUMP}_step4.md"
# PA-AMG with the linear (fixed-coefficient) K-cycle on both PPEs (the solver's own residual report).
for k in 2 4; do
  nice -n 10 build/amg/tools/pamg-solve "$d/systems/step_${k}_pressure.mtx" --rhs "$d/systems/step_${k}_pressure_rhs.mtx" \
    --solver bicgstab --precond pa-amg --cycle-coefficients fixed --max-iter 300 --threads 1 --json \
    | tail -n 1 > "$RES/solvers/p${DUMP}_step${k}_pressure_fixed.json"
done
rm -rf "$d/systems"

# The small per-size files of the runs (no liquid_final.csv, no checkpoint).
for d in "$SCRATCH"/runs/p*; do
  mkdir -p "$RES/runs/$(basename "$d")"
  for f in summary.json steps.csv time.txt torque.csv stderr.txt; do  # a failed run has no summary.json
    if [ -f "$d/$f" ]; then cp "$d/$f" "$RES/runs/$(basename "$d")/"; fi
  done
done
/usr/bin/python3 scripts/tank_study_table.py "$RES/runs" --solvers "$RES/solvers" --csv "$RES/study.csv" | tee "$RES/study.md"
/usr/bin/python3 scripts/tank_study_plot.py "$RES/study.csv" "$CHART"
rm -rf "$SCRATCH"
