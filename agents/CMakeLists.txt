# rlnav::agents — replay buffer, exploration noise, DDPG, TD3, SAC, the trainer and evaluator,
# checkpoints and classical controllers.
rlnav_add_module(agents
  PUBLIC rlnav::env rlnav::nn rlnav::io
  PRIVATE Threads::Threads)
