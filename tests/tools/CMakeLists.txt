# Command-line tests run the installed-layout `rlnav` binary end to end.
rlnav_add_test(tools_rollout_command_test SOURCES rollout_command_test.cpp LIBS rlnav::scenarios)
target_compile_definitions(tools_rollout_command_test PRIVATE
  RLNAV_BINARY="$<TARGET_FILE:rlnav>")
add_dependencies(tools_rollout_command_test rlnav)
