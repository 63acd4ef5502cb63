find_package(benchmark REQUIRED)
add_executable(apogee_bench bench_optimize.cpp)
target_link_libraries(apogee_bench PRIVATE apogee_lib benchmark::benchmark)
target_compile_definitions(apogee_bench PRIVATE APOGEE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
