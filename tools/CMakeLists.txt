# The readers of the command line's own input files (ACTIONS.csv, starts files), apart so that
# fuzz/ links them without the program.
add_library(rlnav_tool_inputs STATIC input_files.cpp)
target_include_directories(rlnav_tool_inputs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rlnav_tool_inputs PUBLIC rlnav::env rlnav::eval rlnav::scenarios CLI11::CLI11
                      PRIVATE rlnav::io rlnav_build_flags rlnav_caller_flags)
add_executable(rlnav main.cpp fidelity_command.cpp rollout_command.cpp)
target_link_libraries(rlnav PRIVATE rlnav_tool_inputs rlnav::env rlnav::eval rlnav::scenarios
                      CLI11::CLI11 rlnav_build_flags rlnav_caller_flags)
install(TARGETS rlnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `rlnav check SCENARIO`, `rlnav bench SCENARIO` (docs/scenarios.md).
target_sources(rlnav PRIVATE check_command.cpp bench_command.cpp)
# `rlnav plot ...`, `rlnav video`, `rlnav metrics` (docs/records.md).
target_sources(rlnav PRIVATE plot_command.cpp)
target_link_libraries(rlnav PRIVATE rlnav::render)
# `rlnav encoder dataset|train|eval`.
target_sources(rlnav PRIVATE encoder_command.cpp)
target_link_libraries(rlnav PRIVATE rlnav::encoder)
# `rlnav train`, `rlnav eval` (docs/agents.md).
target_sources(rlnav PRIVATE train_command.cpp eval_command.cpp)
target_link_libraries(rlnav PRIVATE rlnav::agents)
# `rlnav run SCENARIO` and what it shares with `rlnav eval`: recorded episodes, images, progress.
target_sources(rlnav PRIVATE run_command.cpp episodes.cpp progress.cpp)
target_link_libraries(rlnav PRIVATE rlnav::run)
# What every command that writes a run directory shares: the directory lock and Ctrl-C handling.
target_sources(rlnav PRIVATE interrupt.cpp run_directory.cpp)
