find_package(GTest REQUIRED)
include(GoogleTest)

# CTest labels (docs/dev/testing.md): `ctest -L unit` is the fast loop (GoogleTest, under a second
# each); `slow` the GoogleTest cases that take seconds (optimal programs in real air, direct-
# method convergence), marked where they are written: a test or a test suite whose name ends in
# "Slow"; `cli` the command-line tests; `regression` the pinned cases and their independent
# references; `package` the install + find_package consumer build.
set(APOGEE_SLOW_FILTER "*Slow.*:*.*Slow")

# The unit tests mirror the layers (docs/dev/testing.md): tests/LAYER/test_UNIT.cpp tests
# src/LAYER/UNIT.cpp; all are sources of one executable. A test_*.cpp anywhere else under tests/
# stops the configuration, where a glob of the folders would quietly leave it unbuilt (the
# command-line tests, tests/cli/test_*.sh, are CTest tests of their own below).
set(APOGEE_TEST_FOLDERS core models paper solvers case io cli)
file(GLOB_RECURSE APOGEE_TEST_FOUND CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
set(APOGEE_TEST_SOURCES)
foreach(source ${APOGEE_TEST_FOUND})
  file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR} ${source})
  get_filename_component(folder ${relative} DIRECTORY)
  if(NOT folder IN_LIST APOGEE_TEST_FOLDERS)
    string(REPLACE ";" ", " folders "${APOGEE_TEST_FOLDERS}")
    message(FATAL_ERROR "tests/${relative}: a unit test belongs in tests/LAYER/ "
                        "(LAYER one of: ${folders})")
  endif()
  list(APPEND APOGEE_TEST_SOURCES ${source})
endforeach()
# Under ThreadSanitizer (scripts/test --tsan) only the units that run threads are built: the
# sweep's runner and the dispersion (their tests and tests/cli/test_sweeps.sh are what it runs).
if(APOGEE_TSAN)
  list(FILTER APOGEE_TEST_SOURCES INCLUDE REGEX "/tests/(case/test_dispersion|io/test_sweep)[.]cpp$")
endif()
add_executable(apogee_tests ${APOGEE_TEST_SOURCES})
# Shared helpers: tests/support/*.hpp, included as "support/NAME.hpp", and their sources (the
# reference integration of the flight in the launch plane).
target_include_directories(apogee_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_sources(apogee_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/plane_reference.cpp)
# Test files are compiled one by one (their helpers share names) where the libraries are unity
# batches (CMAKE_UNITY_BUILD in the sanitizer builds).
set_target_properties(apogee_tests PROPERTIES UNITY_BUILD OFF)
target_link_libraries(apogee_tests PRIVATE apogee_lib GTest::gtest_main)
target_compile_definitions(apogee_tests PRIVATE
  APOGEE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" APOGEE_BINARY="$<TARGET_FILE:apogee>"
  APOGEE_BUILD_HAS_LIBMVEC=$<BOOL:${APOGEE_HAVE_LIBMVEC}>)
add_dependencies(apogee_tests apogee)
gtest_discover_tests(apogee_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${APOGEE_SLOW_FILTER}"
                     PROPERTIES LABELS unit)
gtest_discover_tests(apogee_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${APOGEE_SLOW_FILTER}"
                     PROPERTIES LABELS slow)

# Tests of the command-line tool as users run it (tests/cli/*.sh, each a CTest test).
file(GLOB APOGEE_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.sh)
foreach(script ${APOGEE_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:apogee> ${PROJECT_SOURCE_DIR})
  set(labels cli)
  if(name MATCHES "^test_regression")
    set(labels regression)
  endif()
  set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS "${labels}")
endforeach()

# The install and the CMake package: a consumer project built with find_package(apogee)
# against an install into a temporary prefix (not under the sanitizers or the fuzzers, whose
# instrumented archives need their runtime in the consumer's link too).
if(NOT APOGEE_SANITIZE AND NOT APOGEE_FUZZ)
  add_test(NAME package.install_and_find_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/test_install.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(package.install_and_find_package PROPERTIES LABELS package)
endif()
add_test(NAME package.layers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/test_layers.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
set_tests_properties(package.layers PROPERTIES LABELS package)
# Every strategy's JSON and CLI name is spelt in the registry only (src/case/strategy.cpp).
add_test(NAME package.strategy_names
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/package/test_strategy_names.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(package.strategy_names PROPERTIES LABELS package)
# Every C++ file under src/ and include/ holds at most 700 lines and opens with a comment saying
# the one concept it holds.
add_test(NAME package.file_shape
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/package/test_file_shape.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(package.file_shape PROPERTIES LABELS package)
