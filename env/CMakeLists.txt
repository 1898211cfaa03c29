# Every src/*.cpp is part of the library (CONFIGURE_DEPENDS: a new file is picked up at build time).
file(GLOB RLNAV_ENV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rlnav_env ${RLNAV_ENV_SOURCES})
add_library(rlnav::env ALIAS rlnav_env)
set_target_properties(rlnav_env PROPERTIES EXPORT_NAME env OUTPUT_NAME rlnav_env)
target_include_directories(rlnav_env PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(rlnav_env PUBLIC ${RLNAV_EIGEN_ABI_DEFINITIONS})
target_link_libraries(rlnav_env
  PUBLIC Eigen3::Eigen Threads::Threads rlnav::io
  PRIVATE rlnav::bullet fcl $<BUILD_INTERFACE:rlnav_build_flags>)
install(TARGETS rlnav_env EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
