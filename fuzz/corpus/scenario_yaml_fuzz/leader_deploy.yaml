# Leader deployment (thesis Section 5.2, Table 5.2): the training world of leader_train.yaml
# "slightly modified": obstacle 1 of Table 4.7 moves at 0.75 m/s instead of 0.50 m/s, and static
# obstacle 3 is removed "to balance it out" (SPEC §5). Everything else is inherited. Lists replace,
# so the obstacle list is written out whole.
base: leader_train.yaml
name: leader_deploy
description: Section 5.2 leader deployment, obstacle 1 at 0.75 m/s, obstacle 3 removed
config:
  world:
    obstacles:
      - {center: [-4.0, 2.0], radius: 0.75, motion: linear, velocity: [0.75, 0.00]}   # 1, faster
      - {center: [2.0, -4.0], radius: 0.50, motion: linear, velocity: [0.00, 0.25]}   # 2
      # 3 at (5, 5), r 0.35 removed
      - {center: [-4.0, -2.0], radius: 0.20}  # 4
      - {center: [3.0, -3.0], radius: 0.80}   # 5
# Table 5.2: 20 randomized trials.
evaluation: {episodes: 20, seed: 5200}
