#!/usr/bin/env bash
# Builds when needed and runs every test suite. Extra arguments go to ctest (e.g. -L bench).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# hypre runs on OpenMPI, which refuses root without these (containers often run as root).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Two test processes (-j 2) of two OpenMP threads each on two cores: with libgomp's default
# (active) wait a thread at a barrier spins while the one it waits for is descheduled, and the
# small per-step loops of the applications' tests then ran 10-100x their one-thread CPU time
# (docs/reliability.md, "CI time"). Passive waiting sleeps instead; results are unchanged (the
# thread count and the static schedules are the same).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

if [[ ! -f build/build.ninja ]]; then
  scripts/build.sh
else
  cmake --build build -j "${PAMG_JOBS:-2}"
fi
ctest --test-dir build --output-on-failure -j 2 "$@"
