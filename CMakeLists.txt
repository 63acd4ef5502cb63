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
include(GNUInstallDirs)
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

# ---- The library in layers (docs/dev/architecture.md) --------------------------------------
# Bottom to top; each layer is a static library linked only to the layer below it. A layer
# compiles against an include tree of its own: ${build}/layers/NAME/apogee/ holds links to its
# own header folder and those of the layers below, and no others, so a header that includes
# one of a higher layer does not compile.
set(APOGEE_LAYERS core models paper solvers case io)
set(previous "")
set(below "")
foreach(layer ${APOGEE_LAYERS})
  set(tree ${CMAKE_BINARY_DIR}/layers/${layer})
  file(MAKE_DIRECTORY ${tree}/apogee)
  foreach(visible ${below} ${layer})
    file(REMOVE ${tree}/apogee/${visible})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/apogee/${visible} ${tree}/apogee/${visible}
         SYMBOLIC)
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${layer}/*.cpp)
  add_library(apogee_${layer} STATIC ${sources})
  target_include_directories(apogee_${layer} PUBLIC $<BUILD_INTERFACE:${tree}>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(previous)
    target_link_libraries(apogee_${layer} PUBLIC apogee_${previous})
  endif()
  set_target_properties(apogee_${layer} PROPERTIES EXPORT_NAME ${layer})
  list(APPEND below ${layer})
  set(previous ${layer})
endforeach()
target_include_directories(apogee_core PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(apogee_core PUBLIC Eigen3::Eigen ${APOGEE_NLOPT} fmt::fmt Boost::headers)
target_link_libraries(apogee_io PUBLIC nlohmann_json::nlohmann_json)
# glibc's vector math library (libmvec, in libc6-dev) on x86-64: exp and log two at a time for
# the quadratures' nodes (include/apogee/core/vector_math.hpp); without it they are computed one
# by one, to the same accuracy. The regression files come from a build with it
# (tests/regression/README.md).
option(APOGEE_USE_LIBMVEC "exp and log of quadrature nodes by glibc's libmvec where it links" ON)
set(APOGEE_HAVE_LIBMVEC OFF)
if(APOGEE_USE_LIBMVEC AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$"
   AND CMAKE_SIZEOF_VOID_P EQUAL 8)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LIBRARIES mvec)
  check_cxx_source_compiles(
    "#include <emmintrin.h>
     extern \"C\" __m128d _ZGVbN2v_exp(__m128d);
     int main() { return static_cast<int>(_mm_cvtsd_f64(_ZGVbN2v_exp(_mm_set1_pd(0.0)))); }"
    APOGEE_LIBMVEC_LINKS)
  unset(CMAKE_REQUIRED_LIBRARIES)
  set(APOGEE_HAVE_LIBMVEC ${APOGEE_LIBMVEC_LINKS})
endif()
if(APOGEE_HAVE_LIBMVEC)
  target_link_libraries(apogee_core PRIVATE mvec)
  set_source_files_properties(src/core/vector_math.cpp PROPERTIES COMPILE_DEFINITIONS
                              APOGEE_HAVE_LIBMVEC=1)
endif()
message(STATUS "apogee: exp and log of quadrature nodes by libmvec: ${APOGEE_HAVE_LIBMVEC}")
# odeint's stepper copies of uninitialised Eigen work vectors (src/models/ascent_steppers.cpp).
set_source_files_properties(src/models/ascent_steppers.cpp PROPERTIES COMPILE_OPTIONS
                            "-Wno-maybe-uninitialized;-Wno-uninitialized")
# The whole library, apogee::apogee for consumers.
add_library(apogee_lib INTERFACE)
target_link_libraries(apogee_lib INTERFACE apogee_io)
set_target_properties(apogee_lib PROPERTIES EXPORT_NAME apogee)

file(GLOB APOGEE_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(apogee ${APOGEE_CLI_SOURCES})
target_link_libraries(apogee PRIVATE apogee_lib CLI11::CLI11)

# ---- Install and the CMake package: find_package(apogee) gives apogee::apogee -----------------
include(CMakePackageConfigHelpers)
set(APOGEE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/apogee)
foreach(layer ${APOGEE_LAYERS})
  list(APPEND APOGEE_LIBRARY_TARGETS apogee_${layer})
endforeach()
install(TARGETS ${APOGEE_LIBRARY_TARGETS} apogee_lib EXPORT apogeeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS apogee RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/apogee DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_BINARY_DIR}/generated/apogee/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/apogee)
install(EXPORT apogeeTargets NAMESPACE apogee:: DESTINATION ${APOGEE_CMAKE_DIR})
configure_package_config_file(cmake/apogeeConfig.cmake.in ${CMAKE_BINARY_DIR}/apogeeConfig.cmake
                              INSTALL_DESTINATION ${APOGEE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/apogeeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/apogeeConfig.cmake ${CMAKE_BINARY_DIR}/apogeeConfigVersion.cmake
        DESTINATION ${APOGEE_CMAKE_DIR})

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
