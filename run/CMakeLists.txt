# rlnav::run — running a scenario's episodes, the one way every door does it (`rlnav run`,
# `rlnav eval`, `rlnav.evaluate`, `rlnav.distributed`): policies by name, the evaluation plan
# (seed and start of episode i), the deployment layers (the follower shield) and the runner that
# records the episodes. Above scenarios (io <- env <- eval, agents <- scenarios <- run <- tools,
# python).
rlnav_add_module(run
  PUBLIC Eigen3::Eigen rlnav::env rlnav::eval rlnav::scenarios rlnav::agents
  PRIVATE rlnav::io)
