# rlnav_add_bench(NAME SOURCES a.cpp LIBS rlnav::env); a module's bench is built when its target is.
function(rlnav_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark rlnav_build_flags)
endfunction()

rlnav_add_bench(env_bench SOURCES env_bench.cpp LIBS rlnav::env rlnav::bullet fcl)
if(TARGET rlnav::nn)
  rlnav_add_bench(nn_bench SOURCES nn_bench.cpp LIBS rlnav::nn)
endif()
if(TARGET rlnav::render)
  rlnav_add_bench(render_bench SOURCES render_bench.cpp LIBS rlnav::render)
endif()
