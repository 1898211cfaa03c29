# rlnav_add_bench(NAME SOURCES a.cpp LIBS rlnav::env)
function(rlnav_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark rlnav_build_flags)
endfunction()

rlnav_add_bench(env_bench SOURCES env_bench.cpp LIBS rlnav::env)
