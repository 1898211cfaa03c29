# rlnav::env — the simulator: World (Bullet), the FCL edge sensor, the gym contract and the envs,
# the vector env. Bullet and FCL stay private: the public headers show only our types and Eigen.
rlnav_add_module(env
  PUBLIC Eigen3::Eigen Threads::Threads rlnav::io
  PRIVATE rlnav::bullet fcl
  DEFINITIONS ${RLNAV_EIGEN_ABI_DEFINITIONS})
