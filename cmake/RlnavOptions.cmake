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
