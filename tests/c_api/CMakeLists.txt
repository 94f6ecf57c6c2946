# The C interface compiled by the C compiler: pamg.h must be valid C, and the library must link
# into a C program (the C++ runtime comes from pamg::amg's link interface).
add_executable(pamg_c_api_test test_c_api.c)
set_target_properties(pamg_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_link_libraries(pamg_c_api_test PRIVATE pamg::amg m pamg_warnings)
add_test(NAME c_api.solve COMMAND pamg_c_api_test)
set_tests_properties(c_api.solve PROPERTIES LABELS c_api TIMEOUT 120 ENVIRONMENT ${PAMG_TEST_ENV})
