# follower_train_precise with each episode's slot drawn from the triangle's two slots and the
# Table 5.3 slot (FollowerConfig::slot_choices, a training aid): the shipped follower was trained
# only directly behind the leader, where the leader's own path is clear, and in the triangle its
# side slots put it 0.75 m off that path (obstacle collisions were 9 of 40 triangle_thesis_hold20
# failures). Resumed from the shipped follower's run (experiments/table_5_3/runs/
# sac_precise_from2900, episode 4,487, with its replay buffer). Env otherwise follower_train's.
base: ../table_5_3/follower_train_precise.yaml
name: follower_train_triangle
description: follower_train_precise with the slot drawn per episode from (-1, 0), (-1, +-0.75)
config:
  slot_choices: [[-1.0, 0.0], [-1.0, 0.75], [-1.0, -0.75]]
