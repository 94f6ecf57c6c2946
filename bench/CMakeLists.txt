# Benchmarks: Google Benchmark kernels (pamg-bench-kernels) and the comparison/scaling driver
# (pamg-bench). Both link only the public pamg::amg target.
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)

# The commit goes into every CSV header. It is read at configure time (re-run cmake after a
# commit, or pass --commit to pamg-bench); "-dirty" marks uncommitted changes.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _pamg_commit
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _pamg_git_rc)
if(NOT _pamg_git_rc EQUAL 0 OR _pamg_commit STREQUAL "")
  set(_pamg_commit "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    RESULT_VARIABLE _pamg_dirty ERROR_QUIET)
  if(NOT _pamg_dirty EQUAL 0)
    string(APPEND _pamg_commit "-dirty")
  endif()
endif()

add_executable(pamg-bench-kernels bench_kernels.cpp)
target_link_libraries(pamg-bench-kernels PRIVATE pamg::amg benchmark::benchmark pamg_warnings)

# pamg-bench-pairing (issue 12): the pairing passes alone, time per entry and aggregate hashes.
add_executable(pamg-bench-pairing pairing_kernel.cpp)
target_link_libraries(pamg-bench-pairing PRIVATE pamg::amg pamg_warnings)

add_executable(pamg-bench pamg_bench.cpp poisson_compare.cpp bench_common.cpp
  setup_profile.cpp remap_profile.cpp)
target_link_libraries(pamg-bench PRIVATE pamg::amg CLI11::CLI11 fmt::fmt pamg_warnings)
target_compile_definitions(pamg-bench PRIVATE PAMG_GIT_COMMIT="${_pamg_commit}")
if(TARGET pamg_mps_cases)
  # dam-break-scaling runs the MPS dam break of mps_app/.
  target_sources(pamg-bench PRIVATE dam_break_scaling.cpp mixing_study.cpp)
  target_link_libraries(pamg-bench PRIVATE pamg_mps_cases)
  target_compile_definitions(pamg-bench PRIVATE PAMG_HAVE_DAM_BREAK=1)
endif()
if(PAMG_WITH_HYPRE)
  # Only HYPRE_config.h is read (version, OpenMP or not) for the CSV header; no hypre calls.
  target_include_directories(pamg-bench SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
  target_compile_definitions(pamg-bench PRIVATE PAMG_HAVE_HYPRE=1)
endif()

# poisson-scaling (issue 4): the scaling study on the particle Poisson matrices of pamg::particles.
if(TARGET pamg::particles)
  target_sources(pamg-bench PRIVATE poisson_scaling.cpp poisson_scaling_helpers.cpp
    poisson_scaling_study.cpp poisson_scaling_measure.cpp scaling_problems.cpp scaling_support.cpp
    suite.cpp matrix_read.cpp cycle_cost.cpp coarse_locality.cpp)
  target_link_libraries(pamg-bench PRIVATE pamg::particles)
  target_compile_definitions(pamg-bench PRIVATE PAMG_BENCH_POISSON_SCALING=1)
endif()

if(PAMG_BUILD_TESTS)
  set(_smoke_solvers "pa-amg,none,direct")
  if(PAMG_WITH_HYPRE)
    string(APPEND _smoke_solvers ",boomeramg,boomeramg-default")
  endif()
  add_test(NAME bench.poisson_compare_smoke
    COMMAND pamg-bench poisson-compare --n 2500 --solvers ${_smoke_solvers} --repeats 2
            --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/poisson_compare.csv)
  add_test(NAME bench.poisson_compare_3d_smoke
    COMMAND pamg-bench poisson-compare --n 4096 --problem poisson3d --solvers ${_smoke_solvers})
  add_test(NAME bench.kernels_smoke
    COMMAND pamg-bench-kernels --benchmark_filter=/256 --benchmark_min_time=0.01)
  add_test(NAME bench.bad_solver_name COMMAND pamg-bench poisson-compare --n 100 --solvers nope)
  # setup-profile at a tiny size, so that the driver cannot rot.
  add_test(NAME bench.setup_profile_smoke
    COMMAND pamg-bench setup-profile --problems poisson2d,poisson3d --n 20000 --threads 1,2
            --repeats 1 --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/setup_profile.csv)
  set_tests_properties(bench.setup_profile_smoke PROPERTIES LABELS bench
    PASS_REGULAR_EXPRESSION "wrote .*setup_profile.csv")
  # remap-profile at a tiny size: it exits 1 when a remap falls back to a full setup or the
  # iterations after the remaps are not the setup's (so the exit status is the test).
  add_test(NAME bench.remap_profile_smoke
    COMMAND pamg-bench remap-profile --grid 120 --repeats 3
            --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/remap_profile.csv)
  set_tests_properties(bench.remap_profile_smoke PROPERTIES LABELS bench)
  # The error must name the known backends (a crash would not print them).
  set_tests_properties(bench.bad_solver_name PROPERTIES PASS_REGULAR_EXPRESSION "known backends:")
  set_tests_properties(bench.poisson_compare_smoke bench.poisson_compare_3d_smoke
    bench.kernels_smoke bench.bad_solver_name PROPERTIES LABELS bench
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=2")
endif()

if(PAMG_BUILD_TESTS AND TARGET pamg::particles)
  # pamg-bench suite at a tiny size over every family, so that the suite cannot rot.
  set(_suite_solvers "pa-amg,pa-amg-flex,pa-amg-auto")
  if(PAMG_WITH_HYPRE)
    string(APPEND _suite_solvers ",boomeramg,boomeramg-pcg")
  endif()
  add_test(NAME bench.suite_smoke
    COMMAND pamg-bench suite --sizes 1500 --solvers ${_suite_solvers}
            --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/suite.csv)
  set_tests_properties(bench.suite_smoke PROPERTIES LABELS bench
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=2")
  # cycle-cost at a tiny size, so that the driver cannot rot.
  add_test(NAME bench.cycle_cost_smoke
    COMMAND pamg-bench cycle-cost --n 20000 --repeats 1 --stream-mb 8
            --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/cycle_cost.csv
            --levels-csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/cycle_cost_levels.csv)
  set_tests_properties(bench.cycle_cost_smoke PROPERTIES LABELS bench
    PASS_REGULAR_EXPRESSION "wrote .*cycle_cost.csv" ENVIRONMENT "OMP_NUM_THREADS=2")
  # coarse-locality at a tiny size, every numbering, so that the driver cannot rot.
  add_test(NAME bench.coarse_locality_smoke
    COMMAND pamg-bench coarse-locality --n 20000 --repeats 1 --numbering first-row,centroid,rcm
            --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/coarse_locality.csv)
  set_tests_properties(bench.coarse_locality_smoke PROPERTIES LABELS bench
    PASS_REGULAR_EXPRESSION "wrote .*coarse_locality.csv" ENVIRONMENT "OMP_NUM_THREADS=2")
  # Every variant and every solver at tiny sizes, so that the scaling study cannot rot. Solver
  # failures on the hard variants are results (exit 1 is expected there); the run must finish
  # and write both CSVs, so the test passes on the driver's closing line.
  set(_scaling_solvers "direct,pa-amg,pa-amg-fcg,none,eigen-ilut")
  set(_scaling_vsolvers "direct,pa-amg,pa-amg-gcr,none")
  if(PAMG_WITH_HYPRE)
    string(APPEND _scaling_solvers ",boomeramg,boomeramg-default")
    string(APPEND _scaling_vsolvers ",boomeramg")
  endif()
  add_test(NAME bench.poisson_scaling_smoke
    COMMAND pamg-bench poisson-scaling --sizes 500,1000 --solvers ${_scaling_solvers}
            --variants base,random-close,radius-3.1,lsmps,dirichlet-one-side --variant-sizes 1000
            --variant-solvers ${_scaling_vsolvers} --accuracy-sizes 1000 --accuracy-tols 1e-4
            --repeats 2 --budget 20 --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/poisson_scaling.csv)
  set_tests_properties(bench.poisson_scaling_smoke PROPERTIES LABELS bench
    PASS_REGULAR_EXPRESSION "histories: .*poisson_scaling_history.csv"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=2")
endif()

if(PAMG_BUILD_TESTS AND TARGET pamg_mps_cases)
  # The dam-break benchmark at tiny sizes with every solver, and one short accuracy run, so that
  # the driver cannot rot. The accuracy run stops early (a few hundred particles do not reach
  # T = 3.3 in the budget of a smoke test), so only the closing line is checked.
  set(_dam_solvers "pa-amg,none,direct")
  if(PAMG_WITH_HYPRE)
    string(APPEND _dam_solvers ",boomeramg")
  endif()
  add_test(NAME bench.dam_break_scaling_smoke
    COMMAND pamg-bench dam-break-scaling --particles 800,1600 --solvers ${_dam_solvers}
            --steps 2 --warmup 2 --accuracy 200 --accuracy-t-end 0.05
            --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/dam_break_scaling.csv
            --accuracy-csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/dam_break_accuracy.csv)
  set_tests_properties(bench.dam_break_scaling_smoke PROPERTIES LABELS bench
    PASS_REGULAR_EXPRESSION "wrote .*dam_break_accuracy.csv"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=2")
endif()

if(PAMG_BUILD_TESTS AND PAMG_WITH_HYPRE AND TARGET pamg_mps_cases AND TARGET pamg::particles)
  # bench/issue12_goals.sh --quick: issue 12's four closing-note measurements (seed against
  # BoomerAMG, suite, setup SpMV-equivalents, dam break with and without reuse) at tiny sizes and
  # the summary CSV, so that the script and its summary cannot rot (about 15 s).
  add_test(NAME bench.issue12_goals_smoke
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/issue12_goals.sh --quick
            --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/issue12_goals
            --gen $<TARGET_FILE:pamg-gen> --solve $<TARGET_FILE:pamg-solve>
            --bench $<TARGET_FILE:pamg-bench>)
  set_tests_properties(bench.issue12_goals_smoke PROPERTIES LABELS bench TIMEOUT 120
    PASS_REGULAR_EXPRESSION "wrote .*issue12_goals.csv: [0-9]+ of [0-9]+ goal rows met")
endif()

if(PAMG_BUILD_TESTS)
  # The dam break with OpenFOAM's interFoam (bench/interfoam/, docs/dam-break.md): the coarsest
  # case (a/10) for about 40 steps, and the extraction of Z(T), H(tau) checked against the field
  # interFoam wrote. interFoam is a study-only dependency (scripts/setup_openfoam.sh): without it
  # the script prints why and exits 77, which CTest reports as skipped.
  # Debian's Python (3.11: tomllib reads the scene), as for the plotting scripts.
  find_program(PAMG_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(PAMG_SYSTEM_PYTHON3)
    add_test(NAME bench.interfoam_dam_break
      COMMAND ${PAMG_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/interfoam/dam_break_interfoam.py
              check --scene ${PROJECT_SOURCE_DIR}/scenes/dam_break.toml)
    set_tests_properties(bench.interfoam_dam_break PROPERTIES LABELS bench SKIP_RETURN_CODE 77
      TIMEOUT 300)
    if(TARGET pamg-mps)
      # The Python error measures of the comparison (front_errors.py) against pamg-mps's own
      # summary.json on a short run: this one needs no interFoam.
      add_test(NAME bench.dam_break_methods_measures
        COMMAND ${PAMG_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/interfoam/dam_break_methods.py
                --verify-with $<TARGET_FILE:pamg-mps>)
      set_tests_properties(bench.dam_break_methods_measures PROPERTIES LABELS bench
        PASS_REGULAR_EXPRESSION "the Python measures reproduce summary.json"
        ENVIRONMENT "OMP_NUM_THREADS=1")
    endif()
  endif()
endif()

if(PAMG_BUILD_TESTS AND TARGET pamg_mps_cases)
  # The mixing study at smoke size: the grid methods and the walk on the tiny scene.
  add_test(NAME bench.mixing_study_smoke
    COMMAND pamg-bench mixing-study --scene ${PROJECT_SOURCE_DIR}/scenes/hybrid_smoke.toml
            --methods fvm,fvm2,mc --pe 1e2,1e4 --resolutions 4
            --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/mixing_study.csv)
  set_tests_properties(bench.mixing_study_smoke PROPERTIES LABELS bench
    PASS_REGULAR_EXPRESSION "wrote .*mixing_study.csv" ENVIRONMENT "OMP_NUM_THREADS=2")
endif()

# pamg-bench-mirrors (issue 9): mirror walls + line of sight against the neighbour search.
if(TARGET pamg::particles)
  add_executable(pamg-bench-mirrors mirror_visibility.cpp bench_common.cpp)
  target_link_libraries(pamg-bench-mirrors PRIVATE pamg::particles CLI11::CLI11 fmt::fmt pamg_warnings)
  target_compile_definitions(pamg-bench-mirrors PRIVATE PAMG_GIT_COMMIT="${_pamg_commit}")
  if(PAMG_WITH_HYPRE)
    target_include_directories(pamg-bench-mirrors SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
    target_compile_definitions(pamg-bench-mirrors PRIVATE PAMG_HAVE_HYPRE=1)
  endif()
  if(PAMG_BUILD_TESTS)
    add_test(NAME bench.mirrors_smoke COMMAND pamg-bench-mirrors --particles 5000 --steps 1
             --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke/mirror_visibility.csv)
    set_tests_properties(bench.mirrors_smoke PROPERTIES LABELS bench ENVIRONMENT "OMP_NUM_THREADS=1")
  endif()
endif()
