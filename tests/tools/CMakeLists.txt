# Command-line tests run the installed-layout `rlnav` binary end to end.
rlnav_add_test(tools_rollout_command_test SOURCES rollout_command_test.cpp LIBS rlnav::scenarios)
target_compile_definitions(tools_rollout_command_test PRIVATE
  RLNAV_BINARY="$<TARGET_FILE:rlnav>")
add_dependencies(tools_rollout_command_test rlnav)
rlnav_add_test(tools_plot_command_test SOURCES plot_command_test.cpp LIBS rlnav::render rlnav::eval)
target_compile_definitions(tools_plot_command_test PRIVATE RLNAV_BINARY="$<TARGET_FILE:rlnav>")
target_link_libraries(tools_plot_command_test PRIVATE opencv_core opencv_videoio)
add_dependencies(tools_plot_command_test rlnav)
# `rlnav run`, `rlnav eval` images, `rlnav train` defaults from the scenario, `encoder dataset
# --config`: the binary end to end, its files read back.
foreach(test run_command eval_command)
  rlnav_add_test(tools_${test}_test SOURCES ${test}_test.cpp LIBS rlnav::render rlnav::eval)
  target_compile_definitions(tools_${test}_test PRIVATE RLNAV_BINARY="$<TARGET_FILE:rlnav>")
  add_dependencies(tools_${test}_test rlnav)
endforeach()
# Issue 14: what careless or hostile input does to every command that writes (docs/reliability.md).
rlnav_add_test(tools_reliability_test SOURCES reliability_test.cpp LIBS rlnav::eval)
target_compile_definitions(tools_reliability_test PRIVATE RLNAV_BINARY="$<TARGET_FILE:rlnav>")
add_dependencies(tools_reliability_test rlnav)
# The tool's own pieces, their sources compiled into the test (tests/tools/<file>_test.cpp mirrors
# tools/<file>.cpp).
foreach(file run_directory progress interrupt)
  rlnav_add_test(tools_${file}_test SOURCES ${file}_test.cpp ${PROJECT_SOURCE_DIR}/tools/${file}.cpp
                 LIBS rlnav::run rlnav::io CLI11::CLI11)
  target_include_directories(tools_${file}_test PRIVATE ${PROJECT_SOURCE_DIR}/tools)
endforeach()
# The other commands end to end: tests/tools/<command>_command_test.cpp mirrors
# tools/<command>_command.cpp.
foreach(command check bench encoder train fidelity)
  rlnav_add_test(tools_${command}_command_test SOURCES ${command}_command_test.cpp
                 LIBS rlnav::encoder rlnav::eval rlnav::io)
  target_compile_definitions(tools_${command}_command_test PRIVATE
    RLNAV_BINARY="$<TARGET_FILE:rlnav>")
  add_dependencies(tools_${command}_command_test rlnav)
endforeach()
# What `run` and `eval` share (tools/episodes.cpp), its source compiled into the test.
rlnav_add_test(tools_episodes_test SOURCES episodes_test.cpp ${PROJECT_SOURCE_DIR}/tools/episodes.cpp
               LIBS rlnav::run rlnav::render CLI11::CLI11)
target_include_directories(tools_episodes_test PRIVATE ${PROJECT_SOURCE_DIR}/tools)
# The program itself (tools/main.cpp): commands, version, exit codes.
rlnav_add_test(tools_main_test SOURCES main_test.cpp LIBS rlnav::io)
target_compile_definitions(tools_main_test PRIVATE RLNAV_BINARY="$<TARGET_FILE:rlnav>")
add_dependencies(tools_main_test rlnav)
# Issue 14: SIGKILL at random moments of train, encoder train, run and eval (3 tries each here; the
# documented run has 50) and a full disk for every writer (docs/reliability.md).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME tools_fault_injection
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fault_injection.py
                   --rlnav $<TARGET_FILE:rlnav> --tries 3)
  set_tests_properties(tools_fault_injection PROPERTIES LABELS slow TIMEOUT 1500)
endif()
# ScenarioWarnings at the commands that load a scenario (check, run): once, on stderr.
rlnav_add_test(tools_scenario_warnings_test SOURCES scenario_warnings_test.cpp LIBS rlnav::io)
target_compile_definitions(tools_scenario_warnings_test PRIVATE RLNAV_BINARY="$<TARGET_FILE:rlnav>")
add_dependencies(tools_scenario_warnings_test rlnav)
