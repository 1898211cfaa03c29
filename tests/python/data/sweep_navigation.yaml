# A navigation training small enough for the sweep tests (tests/python/test_distributed_sweep.py):
# 64-wide networks, episodes of at most 10 s, an evaluation every 5 episodes and a checkpoint
# (with the replay buffer) after every episode.
base: ../../../scenarios/navigation.yaml
name: sweep_navigation
config:
  max_steps: 100
agent:
  sac: {hidden: [64, 64]}
  td3: {hidden: [64, 64]}
  ddpg: {hidden: [64, 64]}
training:
  max_episodes: 40
  batch_size: 128
  warmup_actions: 64
  eval_every: 5
  eval_episodes: 2
  checkpoint_every: 1
  stop_score: 1.0e9       # never: every trial runs its max_episodes
