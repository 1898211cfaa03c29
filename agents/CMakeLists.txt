# rlnav::agents — replay buffer, exploration noise, DDPG, TD3, SAC, the trainer and evaluator,
# checkpoints and classical controllers. Every src/*.cpp is part of the library.
file(GLOB RLNAV_AGENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rlnav_agents ${RLNAV_AGENTS_SOURCES})
add_library(rlnav::agents ALIAS rlnav_agents)
set_target_properties(rlnav_agents PROPERTIES EXPORT_NAME agents OUTPUT_NAME rlnav_agents)
target_include_directories(rlnav_agents PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rlnav_agents
  PUBLIC rlnav::env rlnav::nn
  PRIVATE rlnav::io Threads::Threads $<BUILD_INTERFACE:rlnav_build_flags>)
install(TARGETS rlnav_agents EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
