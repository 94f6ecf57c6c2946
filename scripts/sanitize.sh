#!/usr/bin/env bash
# Builds the unit suites with AddressSanitizer + UndefinedBehaviorSanitizer (-DPAMG_SANITIZE=ON,
# its own build directory build-sanitize/) and runs them: amg (the failure-mode and fuzz
# regression tests included), particles, the C API, and the applications' checkpoint, resume
# and resource tests. Any out-of-bounds access, undefined behaviour or leak fails.
# Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${PAMG_SANITIZE_BUILD:-build-sanitize}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Sleeping, not spinning, OpenMP waits: -j 2 x 2 threads on two cores (scripts/test.sh).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

if [[ ! -f $build/build.ninja ]]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  # Without hypre: none of the suites run here needs it (its comparison tests are compiled out),
  # and without it no test binary loads OpenMPI, whose dlclose'd plugins leak in frames that
  # LeakSanitizer can only call "<unknown module>" -- so leak checking can stay on. The hypre
  # backend itself is covered by the test stage (scripts/test.sh), without the sanitizers.
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPAMG_SANITIZE=ON \
    -DPAMG_WITH_HYPRE=OFF -DPAMG_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
fi
cmake --build "$build" -j "${PAMG_JOBS:-2}" --target pamg_amg_tests pamg_particles_tests \
  pamg_c_api_test pamg_apps_reliability_tests pamg-mps pamg-gen

# ASan + UBSan + LeakSanitizer: any out-of-bounds access, undefined behaviour or leak fails.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
# The unit suites and the applications' checkpoint, resume, signal and memory-limit tests
# (label reliability: their own executable; the applications' other tests, verification cases
# that take minutes even without the sanitizers' 2-3x, are left to the test stage), in one
# ctest run so that its two jobs stay busy to the end.
ctest --test-dir "$build" --output-on-failure -j 2 -L 'amg|particles|c_api|reliability' "$@"
