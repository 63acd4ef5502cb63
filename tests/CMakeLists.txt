find_package(GTest REQUIRED)
include(GoogleTest)

# CTest labels (docs/dev/testing.md): `ctest -L unit` is the fast loop (GoogleTest, under a second
# each); `slow` the GoogleTest cases that take seconds (optimal programs in real air, direct-
# method convergence); `cli` the command-line tests; `regression` the pinned cases and their
# independent references; `package` the install + find_package consumer build.
set(APOGEE_SLOW_TESTS
    GeneralOptimum.Us1976WithInverseSquareGravity
    DirectOptimal.ConvergesToTheSemiAnalyticOptimum
    DirectOptimal.CopsGoddardBenchmark
    DirectOptimal.PerturbedBenchmarkProgramIsWorse
    DirectOptimal.BoundedThrustMatchesTheSemiAnalyticOptimum
    DirectGeneral.*
    IndirectOptimal.AgreesWithTheDirectMethodOnTheSyntheticModel
    Goddard.ScaledOrShapedArcThrustLowersTheApogee
    FlightLimits.OptimalProgramUnderMaxQAgainstTheConstrainedStructure
    FlightLimits.OptimalProgramWithinAnAccelerationLimitInStandardAir
    FlightLimits.IndirectMaxQInStandardAirAgainstTheDirectMethod
    FlightLimits.IndirectMaxQUnderAThrustBoundInStandardAir
    FlightLimits.IndirectAccelerationLimitInStandardAir
    FlightLimits.IndirectAccelerationAndMaxQLimitsInStandardAir
    Shooting.ASecondBoundaryArcKeepsTheLimitsAndBeatsTheDirectMethod
    Shooting.AMachHoldUnderABoundOrALimit
    Shooting.JumpsAcrossKinksFromTheFailedIndirectProgram
    Shooting.TheDirectMethodAtManySegmentsConfirmsABoundedKinkStructure)
list(JOIN APOGEE_SLOW_TESTS ":" APOGEE_SLOW_FILTER)

# Every tests/test_*.cpp is a unit-test source of one executable.
file(GLOB APOGEE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(apogee_tests ${APOGEE_TEST_SOURCES})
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
