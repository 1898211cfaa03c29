# rlnav::scenarios — the strict YAML loader (scenario and world files), the named scenario
# builders, and the scenario data: one *.yaml per experiment here, example worlds under worlds/.
# yaml-cpp stays private: the public headers show only rlnav and standard types.
add_library(rlnav_scenarios
  src/builders.cpp
  src/scenario.cpp
  src/world_yaml.cpp
  src/yaml_node.cpp)
add_library(rlnav::scenarios ALIAS rlnav_scenarios)
set_target_properties(rlnav_scenarios PROPERTIES EXPORT_NAME scenarios OUTPUT_NAME rlnav_scenarios)
target_include_directories(rlnav_scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rlnav_scenarios
  PUBLIC rlnav::env rlnav::io
  PRIVATE yaml-cpp $<BUILD_INTERFACE:rlnav_build_flags>)
# Where BuiltinScenario looks (ScenarioDirectory): the source tree while it exists, else the
# installed copy.
target_compile_definitions(rlnav_scenarios PRIVATE
  RLNAV_SCENARIOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  RLNAV_SCENARIOS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/rlnav/scenarios")
install(TARGETS rlnav_scenarios EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rlnav/worlds)
file(GLOB RLNAV_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.yaml)
install(FILES ${RLNAV_SCENARIO_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/rlnav/scenarios)
