# The fuzz targets of fuzz/ replayed over their seed corpora and the inputs that once failed
# (fuzz/regressions/NAME), with the compiler and sanitizers of this preset: the regression tests of
# what fuzzing found (fuzz/README.md). The libFuzzer builds themselves are the fuzz preset's.
set(fuzz_dir ${PROJECT_SOURCE_DIR}/fuzz)
# rlnav_fuzz_target(NAME LIBS lib... [MAX_LEN bytes] [RSS_LIMIT_MB mb]), called for every target of
# fuzz/targets.cmake: fuzz_replay_NAME. The limits are libFuzzer's; a replay has none.
function(rlnav_fuzz_target name)
  cmake_parse_arguments(ARG "" "MAX_LEN;RSS_LIMIT_MB" "LIBS" ${ARGN})
  add_executable(fuzz_replay_${name} ${fuzz_dir}/${name}.cpp replay_main.cpp)
  target_include_directories(fuzz_replay_${name} PRIVATE ${fuzz_dir})
  target_link_libraries(fuzz_replay_${name} PRIVATE ${ARG_LIBS} rlnav_build_flags rlnav_caller_flags)
  target_compile_definitions(fuzz_replay_${name} PRIVATE RLNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(dirs ${fuzz_dir}/corpus/${name})
  if(EXISTS ${fuzz_dir}/regressions/${name})
    list(APPEND dirs ${fuzz_dir}/regressions/${name})
  endif()
  add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${dirs})
endfunction()

include(${fuzz_dir}/targets.cmake)
