# Installs this build tree into a prefix under the build directory, then configures, builds and
# runs a separate consumer project that finds pamg with find_package(pamg CONFIG REQUIRED).
add_test(NAME install.consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DGENERATOR=${CMAKE_GENERATOR}
    -DBUILD_TYPE=$<CONFIG>
    -DC_COMPILER=${CMAKE_C_COMPILER}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
# The install copies every built target, so it must not race a build (run the tests after the
# build, as scripts/test.sh does). It does not need the machine to itself: the other tests only
# read the build tree. Not RUN_SERIAL, which held it back to run alone after all others (11 s
# of CI's test stage with one job idle); COST starts it first, beside the other job.
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 600 COST 60)
