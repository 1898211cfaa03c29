# rlnav::scenarios — the strict YAML loader (scenario, world and encoder dataset files), the named
# scenario builders, and the scenario data: one *.yaml per experiment here, example worlds under
# worlds/. yaml-cpp stays private: the public headers show only rlnav and standard types.
# Scenarios sit above encoder and agents (env <- encoder/agents <- scenarios <- tools): a scenario
# builds its env with the LSTM encoder or a classical or trained leader, and holds the agent's
# hyper-parameters and training settings as the agents' own config structs.
add_library(rlnav_scenarios
  src/builders.cpp
  src/config_yaml.cpp
  src/scenario.cpp
  src/world_yaml.cpp
  src/yaml_node.cpp)
add_library(rlnav::scenarios ALIAS rlnav_scenarios)
set_target_properties(rlnav_scenarios PROPERTIES EXPORT_NAME scenarios OUTPUT_NAME rlnav_scenarios)
target_include_directories(rlnav_scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rlnav_scenarios
  PUBLIC rlnav::env rlnav::io rlnav::encoder rlnav::agents
  PRIVATE yaml-cpp $<BUILD_INTERFACE:rlnav_build_flags>)
# Where BuiltinScenario looks (ScenarioDirectory): the source tree while it exists, else the
# installed copy.
target_compile_definitions(rlnav_scenarios PRIVATE
  RLNAV_SCENARIOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  RLNAV_SCENARIOS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/rlnav/scenarios"
  RLNAV_MODELS_SOURCE_DIR="${PROJECT_SOURCE_DIR}/models"
  RLNAV_MODELS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/rlnav/models")
install(TARGETS rlnav_scenarios EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rlnav/worlds)
file(GLOB RLNAV_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.yaml)
install(FILES ${RLNAV_SCENARIO_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/rlnav/scenarios)
# The shipped models the scenarios name (`model: encoder.rlnn`), found by ModelDirectory().
file(GLOB RLNAV_MODEL_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/*.rlnn
     ${PROJECT_SOURCE_DIR}/models/*.policy)
install(FILES ${RLNAV_MODEL_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/rlnav/models)
