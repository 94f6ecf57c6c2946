# One test file per component (test_<stem>.cpp), all in one executable.
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(pamg_amg_tests ${_tests})
target_link_libraries(pamg_amg_tests PRIVATE pamg::amg GTest::gtest_main pamg_warnings)
if(PAMG_WITH_HYPRE)
  target_compile_definitions(pamg_amg_tests PRIVATE PAMG_HAVE_HYPRE=1)
endif()
gtest_discover_tests(pamg_amg_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS amg ENVIRONMENT ${PAMG_TEST_ENV})
