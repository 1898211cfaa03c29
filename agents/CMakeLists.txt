# rlnav::agent_configs — the header-only settings of the agents, the trainer and the follower
# shield with their schemas (agents/configs/include/rlnav/agents/configs.h): what a scenario holds
# and checks without linking the agents (rlnav::scenario_files uses it).
add_library(rlnav_agent_configs INTERFACE)
add_library(rlnav::agent_configs ALIAS rlnav_agent_configs)
set_target_properties(rlnav_agent_configs PROPERTIES EXPORT_NAME agent_configs)
target_compile_features(rlnav_agent_configs INTERFACE cxx_std_20)
target_include_directories(rlnav_agent_configs INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/configs/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rlnav_agent_configs INTERFACE rlnav::env)
install(TARGETS rlnav_agent_configs EXPORT rlnavTargets)
install(DIRECTORY configs/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# rlnav::agents — replay buffer, exploration noise, DDPG, TD3, SAC, the trainer and evaluator,
# checkpoints and classical controllers.
rlnav_add_module(agents
  PUBLIC rlnav::agent_configs rlnav::env rlnav::nn rlnav::io
  PRIVATE Threads::Threads)
