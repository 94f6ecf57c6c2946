include(GoogleTest)
# Every test process sleeps, not spins, at an OpenMP barrier: ctest -j 2 runs two processes of
# two threads each on two cores, and with libgomp's default (active) wait a thread spins while
# the one it waits for is descheduled; the applications' small per-step loops then took 10-100x
# their one-thread CPU time (docs/reliability.md, "CI time"). The thread count and the static
# schedules stay as they were, and with them every result.
set(PAMG_TEST_ENV OMP_WAIT_POLICY=passive)
add_subdirectory(amg)
add_subdirectory(c_api)
add_subdirectory(tools)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/particles/CMakeLists.txt AND TARGET pamg_particles)
  add_subdirectory(particles)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt AND PAMG_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/install/CMakeLists.txt)
  add_subdirectory(install)
endif()
# The pages link each other and their charts by relative path and anchor: a moved page or a renamed
# heading breaks a link silently, so the checker runs with the tests.
find_program(PAMG_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(PAMG_SYSTEM_PYTHON)
  add_test(NAME docs.links
           COMMAND sh -c "${PAMG_SYSTEM_PYTHON} scripts/check_doc_links.py README.md docs/*.md docs/history/*.md"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
