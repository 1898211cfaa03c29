# One test executable per <file>_test.cpp, named encoder_<file>_test (the allocation test replaces
# the process allocator, so it must be a binary of its own anyway).
file(GLOB RLNAV_ENCODER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${RLNAV_ENCODER_TESTS})
  get_filename_component(stem ${source} NAME_WE)
  rlnav_add_test(encoder_${stem} SOURCES ${source} LIBS rlnav::encoder LABELS encoder)
endforeach()
# The command-line test runs the `rlnav` binary end to end.
if(TARGET encoder_encoder_command_test)
  target_compile_definitions(encoder_encoder_command_test PRIVATE
    RLNAV_BINARY="$<TARGET_FILE:rlnav>")
  add_dependencies(encoder_encoder_command_test rlnav)
endif()
