#!/usr/bin/env bash
# The setup at 1 and 2 threads, two builds of pamg-bench alternating in separate processes (a
# shared machine drifts): per round base t1, branch t1, base t2, branch t2, for each solver.
# Each process is `pamg-bench setup-profile --hand-over --no-solve` on one matrix with its
# rounds (--repeats); scripts/setup_threads_summary.py takes each process's fastest round.
#
#   scripts/setup_threads_ab.sh BASE_PAMG_BENCH BRANCH_PAMG_BENCH OUT_DIR [ROUNDS] [REPEATS] [SOLVERS]
# SOLVERS: comma list of --solver values (default auto,bicgstab). 2 threads run bound
# (OMP_PROC_BIND=true OMP_PLACES=cores), as bench/issue12_goals.sh runs them.
set -euo pipefail
base=$1 branch=$2 out=$3 rounds=${4:-3} repeats=${5:-3} solvers=${6:-auto,bicgstab}
matrix=${MATRIX:-/tmp/pamg_seed_1e6.petsc}
[[ -x $base && -x $branch && -s $matrix ]] || { echo "setup_threads_ab: need two pamg-bench binaries and $matrix" >&2; exit 1; }
mkdir -p "$out"
for ((r = 1; r <= rounds; ++r)); do
  for s in ${solvers//,/ }; do
    for t in 1 2; do
      for side in base branch; do
        exe=$base; [[ $side == branch ]] && exe=$branch
        env=(OMP_NUM_THREADS=$t)
        ((t > 1)) && env+=(OMP_PROC_BIND=true OMP_PLACES=cores)
        env "${env[@]}" nice "$exe" setup-profile --matrix "$matrix" --matrix-name seed --problems '' \
          --threads "$t" --repeats "$repeats" --no-solve --hand-over --solver "$s" \
          --csv "$out/${side}_${s}_t${t}_r${r}.csv" > /dev/null
      done
    done
  done
done
