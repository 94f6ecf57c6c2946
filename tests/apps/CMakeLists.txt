# The applications' cases: called as functions (GoogleTest, asserting errors and orders) and
# through the command line at small size (the CSV the case promises).
# The checkpoint, resume, signal and memory-limit tests are their own executable, so that the
# sanitizer stage (scripts/sanitize.sh) builds just them and not the 13 other test files.
set(_reliability ${CMAKE_CURRENT_SOURCE_DIR}/test_dam_break_resume.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_tank_resume.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_hybrid_resume.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_dam_break_memory.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_tank_memory.cpp)
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM _tests ${_reliability})
find_package(nlohmann_json 3 CONFIG REQUIRED)
foreach(_exe pamg_apps_tests pamg_apps_reliability_tests)
  if(_exe STREQUAL pamg_apps_tests)
    add_executable(${_exe} ${_tests})
    set(_labels apps)
  else()
    add_executable(${_exe} ${_reliability})
    # One label only: gtest_discover_tests (CMake 3.25) splits a list value into property names.
    set(_labels reliability)
  endif()
  target_link_libraries(${_exe} PRIVATE pamg_mps_cases GTest::gtest_main
    nlohmann_json::nlohmann_json pamg_warnings)
  target_compile_definitions(${_exe} PRIVATE PAMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PAMG_MPS_EXE="$<TARGET_FILE:pamg-mps>")
  add_dependencies(${_exe} pamg-mps)  # the resume tests run the binary
  gtest_discover_tests(${_exe} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${_labels}"
    ENVIRONMENT ${PAMG_TEST_ENV})
endforeach()
# The longest cases start first (COST; after the discovered tests, which it needs defined).
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/ctest_costs.cmake)

set(_out ${CMAKE_CURRENT_BINARY_DIR}/verify_diffusion1d)
add_test(NAME apps.verify_diffusion1d_cli
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:pamg-mps> -DOUT=${_out}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_verify_diffusion1d.cmake)
set_tests_properties(apps.verify_diffusion1d_cli PROPERTIES LABELS apps TIMEOUT 300)

# pamg-mps hybrid at smoke size: every method writes summary.json with the promised keys.
set(_hy_out ${CMAKE_CURRENT_BINARY_DIR}/hybrid_smoke)
foreach(_m hybrid fvm fvm2 mc)
  add_test(NAME apps.hybrid_cli_${_m}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:pamg-mps> -DMETHOD=${_m} -DOUT=${_hy_out}/${_m}
            -DSCENE=${PROJECT_SOURCE_DIR}/scenes/hybrid_smoke.toml
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_hybrid_cli.cmake)
  set_tests_properties(apps.hybrid_cli_${_m} PROPERTIES LABELS apps TIMEOUT 300
    ENVIRONMENT "OMP_NUM_THREADS=2;${PAMG_TEST_ENV}")
endforeach()
add_test(NAME apps.hybrid_cli_bad_method COMMAND pamg-mps hybrid --method nope --out ${_hy_out}/bad)
set_tests_properties(apps.hybrid_cli_bad_method PROPERTIES LABELS apps
  PASS_REGULAR_EXPRESSION "not one of hybrid, fvm, fvm2, mc")

# verify poiseuille through the command line at small size (issue 9): the summary is written.
add_test(NAME apps.verify_poiseuille_cli
  COMMAND pamg-mps verify poiseuille --resolution 6 --no-plot --out ${CMAKE_CURRENT_BINARY_DIR}/verify_poiseuille)
set_tests_properties(apps.verify_poiseuille_cli PROPERTIES LABELS apps TIMEOUT 120
  PASS_REGULAR_EXPRESSION "observed order [0-9.]+" ENVIRONMENT "OMP_NUM_THREADS=1")
# verify cylinder through the command line, short (issue 9): the summary line and summary.json.
add_test(NAME apps.verify_cylinder_cli
  COMMAND pamg-mps verify cylinder --resolution 8 --length 0.6 --end-time 0.3 --average 0.1 --no-plot
          --out ${CMAKE_CURRENT_BINARY_DIR}/verify_cylinder)
set_tests_properties(apps.verify_cylinder_cli PROPERTIES LABELS apps TIMEOUT 120
  PASS_REGULAR_EXPRESSION "resolution +8: [0-9]+ particles, [0-9]+ steps, C_D [0-9.]+" ENVIRONMENT "OMP_NUM_THREADS=1")
# verify corner through the command line, short (issue 9): the per-method lines and summary.json.
add_test(NAME apps.verify_corner_cli
  COMMAND pamg-mps verify corner --resolution 8 --end-time 0.05 --no-plot
          --out ${CMAKE_CURRENT_BINARY_DIR}/verify_corner)
set_tests_properties(apps.verify_corner_cli PROPERTIES LABELS apps TIMEOUT 120
  PASS_REGULAR_EXPRESSION "30 deg mirror_lsmps_unguarded .*escaped [0-9]+" ENVIRONMENT "OMP_NUM_THREADS=1")
# verify rotating-disk through the command line, small (issue 10): the torque line is printed.
add_test(NAME apps.verify_rotating_disk_cli
  COMMAND pamg-mps verify rotating-disk --resolution 2 --steps 1 --out ${CMAKE_CURRENT_BINARY_DIR}/verify_rotating_disk)
set_tests_properties(apps.verify_rotating_disk_cli PROPERTIES LABELS apps TIMEOUT 120
  PASS_REGULAR_EXPRESSION "torque / exact")
add_test(NAME apps.verify_rotating_disk_broadside_cli
  COMMAND pamg-mps verify rotating-disk --broadside --incremental --resolution 2 --steps 1 --out ${CMAKE_CURRENT_BINARY_DIR}/verify_rotating_disk_broadside)
set_tests_properties(apps.verify_rotating_disk_broadside_cli PROPERTIES LABELS apps TIMEOUT 120
  PASS_REGULAR_EXPRESSION "torque / exact")
# Session 12: the march accelerated, from a continuation (3 steps at theta 0.9, then 0.97).
add_test(NAME apps.verify_rotating_disk_anderson_cli
  COMMAND pamg-mps verify rotating-disk --broadside --incremental --pressure-keep 0.97 --start-pressure-keep 0.9
          --start-steps 3 --anderson 5 --residual-tolerance 1e-3 --dt-l0 1.6 --resolution 2 --steps 8
          --out ${CMAKE_CURRENT_BINARY_DIR}/verify_rotating_disk_anderson)
set_tests_properties(apps.verify_rotating_disk_anderson_cli PROPERTIES LABELS apps TIMEOUT 120
  PASS_REGULAR_EXPRESSION "growth of the last change [0-9.]+, residual")
add_test(NAME apps.verify_hydrostatic_cli
  COMMAND pamg-mps verify hydrostatic --resolution 8 --end-time 0.2 --no-plot
          --out ${CMAKE_CURRENT_BINARY_DIR}/verify_hydrostatic)
set_tests_properties(apps.verify_hydrostatic_cli PROPERTIES LABELS apps TIMEOUT 120
  PASS_REGULAR_EXPRESSION "wall_particles +bottom pressure error" ENVIRONMENT "OMP_NUM_THREADS=1")

# pamg-mps dam-break --walls (issue 9): a short run with mirror walls writes its summary with
# the wall model and no wall particles; an unknown wall model is refused with the accepted names.
add_test(NAME apps.dam_break_cli_walls_mirror
  COMMAND pamg-mps dam-break --walls mirror --particles 200 --t-end 0.02 --no-plot
          --out ${CMAKE_CURRENT_BINARY_DIR}/dam_break_walls_mirror)
set_tests_properties(apps.dam_break_cli_walls_mirror PROPERTIES LABELS apps TIMEOUT 120
  PASS_REGULAR_EXPRESSION "200 fluid \\+ 0 wall \\+ 0 dummy particles" ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME apps.dam_break_cli_bad_walls
  COMMAND pamg-mps dam-break --walls foo --particles 200 --out ${CMAKE_CURRENT_BINARY_DIR}/dam_break_bad_walls)
set_tests_properties(apps.dam_break_cli_bad_walls PROPERTIES LABELS apps
  PASS_REGULAR_EXPRESSION "--walls = 'foo' is not one of particles, mirror")
# --gradient hydrostatic (issue 9): with the wall particles it is refused, saying why.
add_test(NAME apps.dam_break_cli_gradient_needs_mirror
  COMMAND pamg-mps dam-break --gradient hydrostatic --particles 200 --out ${CMAKE_CURRENT_BINARY_DIR}/dam_break_bad_gradient)
set_tests_properties(apps.dam_break_cli_gradient_needs_mirror PROPERTIES LABELS apps
  PASS_REGULAR_EXPRESSION "mps.gradient = \"hydrostatic\" needs particles.walls = \"mirror\"")
