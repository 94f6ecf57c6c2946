# One test file per component (test_<stem>.cpp), all in one executable.
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(pamg_particles_tests ${_tests})
target_link_libraries(pamg_particles_tests PRIVATE pamg::particles GTest::gtest_main pamg_warnings)
gtest_discover_tests(pamg_particles_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS particles ENVIRONMENT ${PAMG_TEST_ENV})

# The generator tool at small size (the 3D case: 400 -> 7^3 = 343 unknowns).
if(TARGET pamg-gen)
  foreach(_case mps-poisson2d:400 lsmps-poisson2d:400 mps-poisson3d:343 lsmps-poisson3d:343)
    string(REPLACE ":" ";" _pair ${_case})
    list(GET _pair 0 _name)
    list(GET _pair 1 _rows)
    add_test(NAME particles.pamg_gen_${_name}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:pamg-gen> -DCASE=${_name} -DROWS=${_rows}
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/gen_${_name}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_pamg_gen.cmake)
    set_tests_properties(particles.pamg_gen_${_name} PROPERTIES LABELS particles TIMEOUT 60)
  endforeach()
endif()
