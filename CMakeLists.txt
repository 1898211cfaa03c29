cmake_minimum_required(VERSION 3.25)
project(rlnav VERSION 0.1.0 DESCRIPTION "Physics-backed gym environments for mobile-robot RL"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RLNAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RLNAV_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(RLNAV_WERROR "Treat compiler warnings as errors" OFF)
option(RLNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(RLNAV_ARCH "x86-64-v3" CACHE STRING "Target ISA passed to -march (empty: compiler default)")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(RlnavOptions)
include(RlnavDependencies)

# Modules listed in RLNAV_EXCLUDE are left out (for working on one module while another is mid-edit).
set(RLNAV_EXCLUDE "" CACHE STRING "Modules to leave out of the build (development only)")
macro(rlnav_module dir)
  if(NOT "${dir}" IN_LIST RLNAV_EXCLUDE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endmacro()

rlnav_module(io)
rlnav_module(env)
rlnav_module(eval)
rlnav_module(scenarios)
rlnav_module(nn)
rlnav_module(encoder)
rlnav_module(agents)
rlnav_module(render)
add_subdirectory(tools)

if(RLNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RLNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(RlnavPackage)
