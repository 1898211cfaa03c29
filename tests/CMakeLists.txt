# The video tests (render_video_test, the plot command's and reliability test's video cases) need
# a build that writes videos.
if(NOT RLNAV_VIDEO)
  message(FATAL_ERROR "RLNAV_BUILD_TESTS needs RLNAV_VIDEO=ON (the tests write and read videos); "
                      "configure with -DRLNAV_VIDEO=ON or -DRLNAV_BUILD_TESTS=OFF")
endif()
include(GoogleTest)

# One precompiled header for every test file (REUSE_FROM), as for the modules
# (cmake/RlnavModule.cmake) with GoogleTest added: the standard library, Eigen and GoogleTest are
# parsed once per build instead of once per file, which halves a test file's compile time (5.1 s to
# 2.5 s for tests/env/edge_sensor_test.cpp, release). It is made by an executable (executables get
# -fPIE, libraries -fPIC) with the flags, Eigen definitions and libraries every test is given.
# The definitions the test files themselves set (RLNAV_TEST_DATA_DIR, ...) appear in none of these
# headers, as GCC requires.
if(RLNAV_PRECOMPILED_HEADERS)
  add_executable(rlnav_test_precompiled support/precompiled_main.cpp)
  target_link_libraries(rlnav_test_precompiled PRIVATE Eigen3::Eigen GTest::gtest rlnav_build_flags
                                                       rlnav_caller_flags)
  target_compile_definitions(rlnav_test_precompiled PRIVATE ${RLNAV_NN_EIGEN_DEFINITIONS})
  target_compile_options(rlnav_test_precompiled PRIVATE -Winvalid-pch)
  target_precompile_headers(rlnav_test_precompiled PRIVATE
    ${RLNAV_PRECOMPILED_STD_HEADERS} <Eigen/Core> <gtest/gtest.h>)
endif()

# rlnav_add_test(NAME SOURCES a.cpp b.cpp LIBS rlnav::env [LABELS slow])
# One executable per module test file; tests are discovered so that ctest lists every case.
function(rlnav_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} rlnav_test_support GTest::gtest GTest::gtest_main
                                        rlnav_build_flags rlnav_caller_flags)
  target_compile_definitions(${name} PRIVATE
    RLNAV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    RLNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE Eigen3::Eigen)
  target_compile_definitions(${name} PRIVATE ${RLNAV_NN_EIGEN_DEFINITIONS})
  if(RLNAV_PRECOMPILED_HEADERS)
    target_compile_options(${name} PRIVATE -Winvalid-pch)
    target_precompile_headers(${name} REUSE_FROM rlnav_test_precompiled)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# tests/support: what several test files need (scratch directories, running the binary, the
# allocation counter). Headers for every test; the counter, which replaces the process allocator,
# only for the binaries that link rlnav_test_allocation_counter.
add_library(rlnav_test_support INTERFACE)
target_include_directories(rlnav_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
add_library(rlnav_test_allocation_counter OBJECT support/allocation_counter.cpp)
target_link_libraries(rlnav_test_allocation_counter PRIVATE rlnav_test_support rlnav_build_flags
                                                           rlnav_caller_flags)

# tests/<module> for every <module>/ the top-level CMakeLists.txt has added so far, in its order
# (the libraries, then tools): a module RLNAV_EXCLUDE leaves out has no tests either. Then the fuzz
# targets' replays (fuzz/ itself is the fuzz preset's).
get_directory_property(rlnav_module_dirs DIRECTORY ${PROJECT_SOURCE_DIR} SUBDIRECTORIES)
foreach(module_dir ${rlnav_module_dirs})
  get_filename_component(module ${module_dir} NAME)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(fuzz)

# The installed package, moved to another prefix, works on its own (the installed `rlnav`) and for
# a downstream CMake project (not under sanitizers: the consumer is built without them). Its
# scratch directory is outside the build tree (consumer/run.sh), where the source tree is not seen.
if(NOT RLNAV_SANITIZE AND NOT RLNAV_TSAN)
  add_test(NAME install_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install_consumer PROPERTIES LABELS "install" TIMEOUT 600)
endif()
