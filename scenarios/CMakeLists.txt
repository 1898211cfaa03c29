# Two libraries, and the scenario data (one *.yaml per experiment here, example worlds under
# worlds/). yaml-cpp stays private: the public headers show only rlnav and standard types.
# - rlnav::scenario_files (rlnav/scenarios/scenario.h, world_yaml.h, yaml_node.h): the strict YAML
#   loader of scenario and world files, the schemas' validation, the emitter, where the data is
#   found. Above env and io only: loading and validating a scenario links neither the agents nor
#   the encoder nor the networks (the agents' settings are their header-only schemas,
#   rlnav/agents/configs.h).
# - rlnav::scenarios (rlnav/scenarios/build.h, encoder_dataset.h): building a scenario's env with
#   the LSTM encoder or a classical or trained leader, the training env, the follower shields, and
#   encoder dataset files. Above encoder and agents (env <- encoder/agents <- scenarios <- run).
set(RLNAV_SCENARIO_FILES_SOURCES src/config_yaml.cpp src/directories.cpp src/scenario.cpp
    src/scenario_emit.cpp src/validate.cpp src/warnings.cpp src/world_yaml.cpp src/yaml_node.cpp)
rlnav_add_module(scenario_files SOURCES ${RLNAV_SCENARIO_FILES_SOURCES}
  PUBLIC rlnav::agent_configs rlnav::env rlnav::io
  PRIVATE yaml-cpp ${CMAKE_DL_LIBS})
rlnav_add_module(scenarios SOURCES src/builders.cpp src/encoder_dataset.cpp
  PUBLIC rlnav::scenario_files rlnav::env rlnav::io rlnav::encoder rlnav::agents
  PRIVATE yaml-cpp)
# Every source is one library's.
file(GLOB rlnav_scenarios_all RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
foreach(source ${rlnav_scenarios_all})
  if(NOT source IN_LIST RLNAV_SCENARIO_FILES_SOURCES AND NOT source STREQUAL "src/builders.cpp"
     AND NOT source STREQUAL "src/encoder_dataset.cpp")
    message(FATAL_ERROR "scenarios/${source} belongs to neither rlnav::scenario_files nor "
                        "rlnav::scenarios (scenarios/CMakeLists.txt)")
  endif()
endforeach()
# Where ScenarioDirectory() and ModelDirectory() look (directories.cpp, FindDataDirectory): share/rlnav
# relative to the binary the library runs in, as installed (the relative paths from bin/ and
# lib/), so a moved install still works; the source tree only for a binary inside this build
# tree; last the configured prefix.
file(RELATIVE_PATH bin_to_data ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR})
file(RELATIVE_PATH lib_to_data ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR})
# A wheel build (SKBUILD) installs into a new temporary prefix each time: compiled in, that prefix
# made every `pip install .` recompile; the wheel's data is found through the variables its
# package sets (python/rlnav/_data.py), so the configured prefix is left out there.
if(SKBUILD)
  set(rlnav_configured_datadir "")
else()
  set(rlnav_configured_datadir "${CMAKE_INSTALL_FULL_DATADIR}")
endif()
target_compile_definitions(rlnav_scenario_files PRIVATE
  RLNAV_BINDIR_TO_DATADIR="${bin_to_data}"
  RLNAV_LIBDIR_TO_DATADIR="${lib_to_data}"
  RLNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RLNAV_BUILD_DIR="${PROJECT_BINARY_DIR}"
  RLNAV_INSTALL_DATADIR="${rlnav_configured_datadir}")
install(DIRECTORY worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rlnav/worlds)
file(GLOB RLNAV_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.yaml)
install(FILES ${RLNAV_SCENARIO_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/rlnav/scenarios)
# The shipped models the scenarios name (`model: encoder.rlnn`), found by ModelDirectory().
file(GLOB RLNAV_MODEL_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/*.rlnn
     ${PROJECT_SOURCE_DIR}/models/*.policy)
install(FILES ${RLNAV_MODEL_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/rlnav/models)
