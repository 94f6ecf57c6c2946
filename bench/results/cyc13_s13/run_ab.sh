#!/usr/bin/env bash
# Session 13 (cyc13): the K-cycle's construction, main's pamg-bench against the branch's in the
# same run. setup-profile --solver auto --hand-over on the seed, processes alternating base and
# branch, ROUNDS at 1 thread (each process: --repeats 3: round 0 cold, rounds 1-2 warm), then one pair at 2
# threads. Summary: /usr/bin/python3 scripts/cycle_phase_ab.py OUT/setup_t1_*.csv
#   bench/results/cyc13_s13/run_ab.sh BASE_BENCH BRANCH_BENCH OUT [ROUNDS]
set -euo pipefail
base=$1 branch=$2 out=$3 rounds=${4:-3}
matrix=/tmp/pamg_seed_1e6.petsc
mkdir -p "$out"
profile() {  # binary, threads, csv
  OMP_NUM_THREADS=$2 nice "$1" setup-profile --matrix "$matrix" --problems '' --threads "$2" \
    --repeats 3 --solver auto --hand-over --no-solve --csv "$3" > /dev/null
}
for ((r = 1; r <= rounds; ++r)); do
  profile "$base" 1 "$out/setup_t1_base_r$r.csv"
  profile "$branch" 1 "$out/setup_t1_branch_r$r.csv"
done
profile "$base" 2 "$out/setup_t2_base_r1.csv"
profile "$branch" 2 "$out/setup_t2_branch_r1.csv"
