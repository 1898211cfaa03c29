# rlnav::nn — Eigen-only neural-network layers, losses, Adam, gradient clipping and serialization
# shared by the obstacle encoder and the agents. Templates are defined in src/ and explicitly
# instantiated for float (training and inference) and double (finite-difference gradient checks).
rlnav_add_module(nn
  PUBLIC Eigen3::Eigen rlnav::io
  DEFINITIONS ${RLNAV_NN_EIGEN_DEFINITIONS})
# The matrix-product blocking fixed before main in every program (src/product_blocking.cpp): the
# object file is kept although nothing calls it.
target_link_options(rlnav_nn INTERFACE LINKER:--undefined=rlnav_fix_product_blocking)
