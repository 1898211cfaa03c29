# rlnav::eval — studying an env: episode records, the recorder and the records' CSV files, the
# thesis's metrics (Tables 5.1-5.5) and their JSON/markdown files, the episode runner that
# `rlnav run` and `rlnav eval` share, the gym-contract checker (CheckEnv) and the physics
# fidelity study with its RK4 unicycle reference. Above env (io <- env <- eval <- render, tools).
# Every src/*.cpp is part of the library.
file(GLOB RLNAV_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rlnav_eval ${RLNAV_EVAL_SOURCES})
add_library(rlnav::eval ALIAS rlnav_eval)
set_target_properties(rlnav_eval PROPERTIES EXPORT_NAME eval OUTPUT_NAME rlnav_eval)
target_include_directories(rlnav_eval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rlnav_eval
  PUBLIC Eigen3::Eigen rlnav::env
  PRIVATE rlnav::io $<BUILD_INTERFACE:rlnav_build_flags>)
install(TARGETS rlnav_eval EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
