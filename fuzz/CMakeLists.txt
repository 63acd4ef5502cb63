# libFuzzer targets (clang only, -DAPOGEE_FUZZ=ON): scripts/sanitizer-build builds them beside the
# sanitized tests in build-asan/, and scripts/fuzz runs each for a bounded time.
file(GLOB APOGEE_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
add_custom_target(apogee_fuzzers)  # every target below (scripts/fuzz builds it)
foreach(source ${APOGEE_FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE apogee_lib)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(apogee_fuzzers ${name})
endforeach()
