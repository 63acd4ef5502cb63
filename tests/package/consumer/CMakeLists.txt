# A project that uses an installed apogee through its CMake package (tests/package/test_install.sh).
cmake_minimum_required(VERSION 3.25)
project(apogee_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(apogee 0.1 REQUIRED CONFIG)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE apogee::apogee)
