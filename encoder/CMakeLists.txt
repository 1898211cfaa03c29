# rlnav::encoder — the collision dataset of SPEC §6 (labelled with the env's own EdgeSensor), the
# LSTM encoder's supervised training, and the frozen encoder that implements
# rlnav::ObservationEncoder for the envs. Every src/*.cpp is part of the library (CONFIGURE_DEPENDS:
# a new file is picked up at build time).
file(GLOB RLNAV_ENCODER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rlnav_encoder ${RLNAV_ENCODER_SOURCES})
add_library(rlnav::encoder ALIAS rlnav_encoder)
set_target_properties(rlnav_encoder PROPERTIES EXPORT_NAME encoder OUTPUT_NAME rlnav_encoder)
target_include_directories(rlnav_encoder PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rlnav_encoder
  PUBLIC rlnav::env rlnav::nn
  PRIVATE $<BUILD_INTERFACE:rlnav_build_flags>)
install(TARGETS rlnav_encoder EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
