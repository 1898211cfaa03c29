# A navigation training small enough for the sweep tests (tests/python/test_distributed_sweep.py):
# 16-wide networks, short episodes, an evaluation and a checkpoint at every episode.
base: ../../../scenarios/navigation.yaml
name: sweep_navigation
config:
  max_steps: 100
agent:
  sac: {hidden: [16, 16]}
  td3: {hidden: [16, 16]}
  ddpg: {hidden: [16, 16]}
training:
  max_episodes: 8
  batch_size: 32
  warmup_actions: 64
  eval_every: 2
  eval_episodes: 2
  checkpoint_every: 1
