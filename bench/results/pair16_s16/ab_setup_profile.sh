#!/usr/bin/env bash
# Level 0's setup phases, two pamg-bench builds in alternating processes (a shared machine
# drifts): each round runs `setup-profile --solver auto --hand-over` (1 thread unless THREADS is
# set, 5 setups per process, the best kept by the tool) of base then branch on the seed matrix.
#   bench/results/pair16_s16/ab_setup_profile.sh BASE_PAMG_BENCH BRANCH_PAMG_BENCH OUT_DIR [ROUNDS]
# Writes OUT_DIR/{base,branch}_rN.csv; summarise with summarise_ab.py.
set -euo pipefail
base=$1 branch=$2 out=$3 rounds=${4:-3}
threads=${THREADS:-1}
matrix=${MATRIX:-/tmp/pamg_seed_1e6.petsc}
mkdir -p "$out"
for ((r = 1; r <= rounds; ++r)); do
  for side in base branch; do
    exe=$base
    [[ $side == branch ]] && exe=$branch
    OMP_NUM_THREADS=$threads nice "$exe" setup-profile --matrix "$matrix" --problems '' \
      --threads "$threads" --repeats 5 --solver auto --hand-over --csv "$out/${side}_r$r.csv" \
      > /dev/null
  done
done
