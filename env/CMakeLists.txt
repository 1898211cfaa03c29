add_library(rlnav_env
  src/config.cpp
  src/edge_sensor.cpp
  src/fidelity.cpp
  src/gym.cpp
  src/navigation_env.cpp
  src/obstacle_motion.cpp
  src/unicycle_reference.cpp
  src/world.cpp)
add_library(rlnav::env ALIAS rlnav_env)
set_target_properties(rlnav_env PROPERTIES EXPORT_NAME env OUTPUT_NAME rlnav_env)
target_include_directories(rlnav_env PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rlnav_env
  PUBLIC Eigen3::Eigen Threads::Threads rlnav::io
  PRIVATE rlnav::bullet fcl $<BUILD_INTERFACE:rlnav_build_flags>)
install(TARGETS rlnav_env EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
