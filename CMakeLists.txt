cmake_minimum_required(VERSION 3.25)
project(apogee VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Optimal burn for the highest apogee of a sounding rocket (Lee, KSPE 2012)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(APOGEE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(APOGEE_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(APOGEE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(APOGEE_TSAN "Build with ThreadSanitizer (scripts/test --tsan)" OFF)
option(APOGEE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

# Every dependency is a Debian package found through its CMake config (scripts/setup installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
find_package(Boost 1.74 REQUIRED CONFIG)
if(TARGET NLopt::nlopt_cxx)
  set(APOGEE_NLOPT NLopt::nlopt_cxx)
else()
  set(APOGEE_NLOPT NLopt::nlopt)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(APOGEE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(APOGEE_TSAN)
  if(APOGEE_SANITIZE)
    message(FATAL_ERROR "APOGEE_TSAN and APOGEE_SANITIZE cannot be combined (use two build folders)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(APOGEE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "APOGEE_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

configure_file(include/apogee/version.hpp.in ${CMAKE_BINARY_DIR}/generated/apogee/version.hpp @ONLY)

add_library(apogee_core
  src/nozzle.cpp
  src/atmosphere.cpp
  src/paper_model.cpp
  src/coast.cpp
  src/constant_q.cpp
  src/constant_flow.cpp
  src/stationarity.cpp
  src/scalar_search.cpp
  src/optimum.cpp
  src/goddard.cpp
  src/direct_optimal.cpp
  src/spec.cpp
  src/spec_json.cpp
  src/spec_rules.cpp
  src/json_writer.cpp
  src/input_file.cpp
  src/atomic_file.cpp
  src/report.cpp
  src/compare.cpp
  src/sweep.cpp
  src/us1976.cpp
  src/gravity.cpp
  src/thrust.cpp
  src/drag.cpp
  src/flight_model.cpp
  src/adaptive_flight.cpp
  src/general_optimum.cpp
  src/case_solver.cpp
  src/paper_case.cpp
  src/general_case.cpp
  src/liftoff.cpp
  src/ascent_steppers.cpp
)
# odeint's stepper copies of uninitialised Eigen work vectors (src/ascent_steppers.cpp).
set_source_files_properties(src/ascent_steppers.cpp PROPERTIES COMPILE_OPTIONS
                            "-Wno-maybe-uninitialized;-Wno-uninitialized")
target_include_directories(apogee_core PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(apogee_core PUBLIC Eigen3::Eigen ${APOGEE_NLOPT} nlohmann_json::nlohmann_json
                                         fmt::fmt Boost::headers)

add_executable(apogee
  src/cli/main.cpp
  src/cli/common.cpp
  src/cli/simulate.cpp
  src/cli/optimize.cpp
  src/cli/curve.cpp
  src/cli/compare.cpp
)
target_link_libraries(apogee PRIVATE apogee_core CLI11::CLI11)

if(APOGEE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(APOGEE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(APOGEE_FUZZ)
  add_subdirectory(fuzz)
endif()
