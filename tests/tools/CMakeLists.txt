# pamg-solve end to end: a fixture writes the input files, the tests run the tool on them and
# check exit codes, the JSON line and the one-line error message.
if(NOT TARGET pamg-solve)
  return()
endif()
add_executable(pamg_write_test_matrices write_test_matrices.cpp)
target_link_libraries(pamg_write_test_matrices PRIVATE pamg::amg pamg_warnings)

set(_dir ${CMAKE_CURRENT_BINARY_DIR}/data)
add_test(NAME tools.write_matrices COMMAND pamg_write_test_matrices ${_dir})
set_tests_properties(tools.write_matrices PROPERTIES FIXTURES_SETUP tools_data LABELS tools)

function(pamg_tool_test name rc)
  cmake_parse_arguments(T "" "STDERR_REGEX;STDOUT_REGEX;JSON_CONVERGED" "ARGS" ${ARGN})
  # '|' separates the tool's arguments: a ';' would split them into arguments of cmake itself.
  string(REPLACE ";" "|" args "${T_ARGS}")
  set(defs -DTOOL=$<TARGET_FILE:pamg-solve> "-DARGS=${args}" -DEXPECT_RC=${rc})
  if(DEFINED T_STDERR_REGEX)
    list(APPEND defs "-DSTDERR_REGEX=${T_STDERR_REGEX}")
  endif()
  if(DEFINED T_STDOUT_REGEX)
    list(APPEND defs "-DSTDOUT_REGEX=${T_STDOUT_REGEX}")
  endif()
  if(DEFINED T_JSON_CONVERGED)
    list(APPEND defs -DJSON_CONVERGED=${T_JSON_CONVERGED})
  endif()
  add_test(NAME tools.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tool.cmake)
  set_tests_properties(tools.${name} PROPERTIES FIXTURES_REQUIRED tools_data LABELS tools
    TIMEOUT 120)
endfunction()

pamg_tool_test(converges_json 0 ARGS ${_dir}/poisson.mtx --json JSON_CONVERGED true)
pamg_tool_test(converges_rhs_fcg 0 ARGS ${_dir}/poisson.mtx --rhs ${_dir}/poisson_b.mtx --solver fcg
  --tol 1e-10 --threads 2 --json JSON_CONVERGED true)
pamg_tool_test(converges_text 0 ARGS ${_dir}/poisson.mtx --precond direct)
pamg_tool_test(symmetry_declared 0 ARGS ${_dir}/poisson.mtx --symmetry symmetric --json
  JSON_CONVERGED true)
pamg_tool_test(bad_symmetry 2 ARGS ${_dir}/poisson.mtx --symmetry yes STDERR_REGEX "symmetry")
pamg_tool_test(max_iter_not_converged 1 ARGS ${_dir}/poisson.mtx --max-iter 1 --tol 1e-14 --json
  JSON_CONVERGED false)
pamg_tool_test(malformed_file 2 ARGS ${_dir}/bad.mtx STDERR_REGEX "bad\\.mtx:5: .*row index 0 out of range 1\\.\\.3")
pamg_tool_test(missing_file 2 ARGS ${_dir}/missing.mtx STDERR_REGEX "missing\\.mtx: cannot open")
pamg_tool_test(rhs_wrong_size 2 ARGS ${_dir}/poisson.mtx --rhs ${_dir}/short_b.mtx
  STDERR_REGEX "short_b\\.mtx: 5 entries, but .*poisson\\.mtx has 4096 rows")
pamg_tool_test(bad_option 2 ARGS ${_dir}/poisson.mtx --solver nonsense STDERR_REGEX "nonsense")
pamg_tool_test(bad_tolerance 2 ARGS ${_dir}/poisson.mtx --tol -1 STDERR_REGEX "tol")
pamg_tool_test(unknown_backend 2 ARGS ${_dir}/poisson.mtx --precond nonsense STDERR_REGEX "nonsense")
# PETSc binary input, told apart by content; the memory estimate before a run.
pamg_tool_test(converges_petsc 0 ARGS ${_dir}/poisson.petsc --rhs ${_dir}/poisson_b.petsc --json
  JSON_CONVERGED true)
pamg_tool_test(truncated_petsc 2 ARGS ${_dir}/truncated.dat
  STDERR_REGEX "truncated\\.dat: the header's sizes disagree with the file's length")
pamg_tool_test(dry_run_fits 0 ARGS ${_dir}/poisson.petsc --dry-run
  STDOUT_REGEX "PETSc binary, 4096 rows.*peak [0-9.]+ GB.*verdict +fits")
pamg_tool_test(dry_run_refuses 2 ARGS ${_dir}/huge.mtx --dry-run
  STDERR_REGEX "huge\\.mtx: refused: the run needs about [0-9.]+ GB at its peak")
pamg_tool_test(refused_before_reading 2 ARGS ${_dir}/huge.mtx
  STDERR_REGEX "huge\\.mtx: refused: the run needs about")
