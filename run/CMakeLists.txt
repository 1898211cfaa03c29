# rlnav::run — running a scenario's episodes, the one way every door does it (`rlnav run`,
# `rlnav eval`, `rlnav.evaluate`, `rlnav.distributed`): policies by name, the evaluation plan
# (seed and start of episode i), the deployment layers (the follower shield) and the runner that
# records the episodes. Above scenarios (io <- env <- eval, agents <- scenarios <- run <- tools,
# python). Every src/*.cpp is part of the library.
file(GLOB RLNAV_RUN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rlnav_run ${RLNAV_RUN_SOURCES})
add_library(rlnav::run ALIAS rlnav_run)
set_target_properties(rlnav_run PROPERTIES EXPORT_NAME run OUTPUT_NAME rlnav_run)
target_include_directories(rlnav_run PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rlnav_run
  PUBLIC Eigen3::Eigen rlnav::env rlnav::eval rlnav::scenarios rlnav::agents
  PRIVATE rlnav::io $<BUILD_INTERFACE:rlnav_build_flags>)
install(TARGETS rlnav_run EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
