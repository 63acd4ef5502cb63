# libFuzzer targets (clang only): configure with
#   CXX=clang++ cmake -S . -B build-fuzz -DAPOGEE_FUZZ=ON -DAPOGEE_BUILD_TESTS=OFF
# scripts/fuzz does that and runs each target for a bounded time.
file(GLOB APOGEE_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source ${APOGEE_FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE apogee_lib)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
