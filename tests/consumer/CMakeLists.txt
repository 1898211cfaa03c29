# A downstream project: finds the installed rlnav package and links its targets, with the default
# compiler flags of a user's project (no -march), so an ABI mismatch would show here.
cmake_minimum_required(VERSION 3.25)
project(rlnav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(RLNAV_EXAMPLES_DIR "" CACHE PATH "rlnav's examples/ directory")
find_package(rlnav 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rlnav::env)
# An episode recorded through rlnav::eval's runner.
add_executable(record record.cpp)
target_link_libraries(record PRIVATE rlnav::eval)
# The README's C++ example, built exactly as a user would build it.
add_executable(navigate ${RLNAV_EXAMPLES_DIR}/navigate.cpp)
target_link_libraries(navigate PRIVATE rlnav::env)
