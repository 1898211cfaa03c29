# rlnav::scenarios — the strict YAML loader (scenario and world files) and the named scenario data
# under worlds/. yaml-cpp stays private: the public headers show
# only rlnav and standard types.
add_library(rlnav_scenarios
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
install(TARGETS rlnav_scenarios EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rlnav/worlds)
