find_package(benchmark REQUIRED)
add_executable(apogee_bench bench_optimize.cpp)
target_link_libraries(apogee_bench PRIVATE apogee_lib benchmark::benchmark)
