# rlnav::nn — Eigen-only neural-network layers, losses, Adam, gradient clipping and serialization
# shared by the obstacle encoder and the agents. Templates are defined in src/ and explicitly
# instantiated for float (training and inference) and double (finite-difference gradient checks).
add_library(rlnav_nn
  src/activation.cpp
  src/dense.cpp
  src/init.cpp
  src/loss.cpp
  src/lstm.cpp
  src/optimizer.cpp
  src/parameters.cpp
  src/sequential.cpp
  src/serialization.cpp)
add_library(rlnav::nn ALIAS rlnav_nn)
set_target_properties(rlnav_nn PROPERTIES EXPORT_NAME nn)
target_include_directories(rlnav_nn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_definitions(rlnav_nn PUBLIC ${RLNAV_EIGEN_ABI_DEFINITIONS})
target_link_libraries(rlnav_nn PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:rlnav_build_flags>)

install(TARGETS rlnav_nn EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
