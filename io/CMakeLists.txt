# rlnav::io — file plumbing shared by every module: located input errors, a strict CSV reader and
# writer, and atomic file output. No third-party dependency.
rlnav_add_module(io)
# The load-time CPU check (src/cpu_check.cpp): compiled for baseline x86-64 so that it runs on any
# x86-64 CPU, with the psABI level RLNAV_ARCH names (x86-64-vN; 1 for anything else: not checked).
# io is the library every rlnav target links, and --undefined keeps the check's object file in
# every program linking the static archive (nothing calls it, so the linker would leave it out).
set(rlnav_arch_level 1)
if(RLNAV_ARCH MATCHES "^x86-64-v([234])$")
  set(rlnav_arch_level ${CMAKE_MATCH_1})
endif()
set_source_files_properties(src/cpu_check.cpp PROPERTIES
  COMPILE_DEFINITIONS "RLNAV_ARCH_NAME=\"${RLNAV_ARCH}\";RLNAV_ARCH_LEVEL=${rlnav_arch_level}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  # After rlnav_build_flags' -march=${RLNAV_ARCH} on the command line, so this one wins.
  # Not with the precompiled header, which is made for -march=${RLNAV_ARCH}.
  set_source_files_properties(src/cpu_check.cpp PROPERTIES COMPILE_OPTIONS -march=x86-64
                              SKIP_PRECOMPILE_HEADERS ON)
endif()
target_link_options(rlnav_io INTERFACE LINKER:--undefined=rlnav_check_cpu)
