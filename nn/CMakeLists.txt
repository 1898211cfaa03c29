# rlnav::nn — Eigen-only neural-network layers, losses, Adam, gradient clipping and serialization
# shared by the obstacle encoder and the agents. Templates are defined in src/ and explicitly
# instantiated for float (training and inference) and double (finite-difference gradient checks).
rlnav_add_module(nn
  PUBLIC Eigen3::Eigen rlnav::io
  DEFINITIONS ${RLNAV_NN_EIGEN_DEFINITIONS})
