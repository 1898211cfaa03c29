# Compiler flags shared by every rlnav target, attached through one INTERFACE target so that
# nothing leaks into consumers of the installed package.
add_library(rlnav_build_flags INTERFACE)
target_compile_options(rlnav_build_flags INTERFACE
  -Wall -Wextra -Wpedantic
  # Results must not depend on the compiler's choice to fuse multiply-adds (STYLE.md, determinism).
  -ffp-contract=off)
if(RLNAV_ARCH)
  target_compile_options(rlnav_build_flags INTERFACE -march=${RLNAV_ARCH})
endif()
if(RLNAV_WERROR)
  target_compile_options(rlnav_build_flags INTERFACE -Werror)
endif()
if(RLNAV_SANITIZE)
  target_compile_options(rlnav_build_flags INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(rlnav_build_flags INTERFACE -fsanitize=address,undefined)
endif()
if(RLNAV_TSAN)
  if(RLNAV_SANITIZE)
    message(FATAL_ERROR "RLNAV_TSAN and RLNAV_SANITIZE exclude each other (ThreadSanitizer cannot "
                        "run with AddressSanitizer): use the tsan or the asan preset")
  endif()
  target_compile_options(rlnav_build_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(rlnav_build_flags INTERFACE -fsanitize=thread)
endif()
if(RLNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RLNAV_FUZZ needs clang (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}: "
                        "use the fuzz preset (cmake --preset fuzz)")
  endif()
  # Coverage instrumentation for libFuzzer in every rlnav library; the fuzz targets link the
  # fuzzer's main (fuzz/CMakeLists.txt).
  target_compile_options(rlnav_build_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()

# Eigen's alignment is part of the ABI of every public type holding an Eigen object: with AVX
# (-march=x86-64-v3) Eigen aligns to 32 bytes and sizes its allocator accordingly, a consumer built
# without it to 16, and memory allocated on one side would be freed wrongly on the other. rlnav's
# Eigen-facing targets pin 32 bytes (and Eigen's own aligned allocator) PUBLICly, so consumers of the
# installed package agree whatever flags they use. 32, not 16: with 16-byte buffers Eigen's AVX
# reductions start at the first 32-byte boundary, so sums would depend on heap addresses and results
# would not be bit-reproducible.
set(RLNAV_EIGEN_ABI_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=32 EIGEN_MAX_STATIC_ALIGN_BYTES=32
    EIGEN_MALLOC_ALREADY_ALIGNED=0)
# rlnav::nn's fixed-size temporaries are allowed on the stack up to 4 MiB (batch 512,
# docs/results.md); public, so set in the targets that include nn's headers.
set(RLNAV_NN_EIGEN_DEFINITIONS ${RLNAV_EIGEN_ABI_DEFINITIONS} EIGEN_STACK_ALLOCATION_LIMIT=4194304)

# The tests and the command line only call the library: under the sanitizers (the asan preset)
# they are compiled at -O0, the library at the build type's -O1, which keeps the tests' run time
# and cuts the build (tools/plot_command.cpp 21.6 s -> 13.7 s, tests/scenarios/scenario_test.cpp
# 31.4 s -> 15.7 s under ASan). After the build type's flags on the command line, so it wins.
add_library(rlnav_caller_flags INTERFACE)
if(RLNAV_UNOPTIMIZED_CALLERS)
  target_compile_options(rlnav_caller_flags INTERFACE -O0)
endif()

