# A downstream project: finds the installed rlnav package and links its targets.
cmake_minimum_required(VERSION 3.25)
project(rlnav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(rlnav 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rlnav::env)
