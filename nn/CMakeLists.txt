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
target_link_libraries(rlnav_nn PUBLIC Eigen3::Eigen rlnav::io PRIVATE $<BUILD_INTERFACE:rlnav_build_flags>)

install(TARGETS rlnav_nn EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Keep the packing blocks of Eigen's matrix products on the stack (up to 4 MB) instead of one
# malloc per large product: no allocation per training update at batch 512, and no dependence on
# the heap's alignment (GCC aligns alloca to 32 bytes under AVX; a 16-byte heap made the AVX
# kernels' aligned stores crash in Dense::Backward at batch 512). PUBLIC so that every translation
# unit instantiating the kernels agrees.
target_compile_definitions(rlnav_nn PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=4194304)
