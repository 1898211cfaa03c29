# follower_train_wide_precise (starts within 4.5 m of the slot, target entropy -6) with each
# episode's slot drawn from the triangle's two slots (FollowerConfig::slot_choices, a training
# aid): in the triangle the side slots put a follower 0.75 m off the leader's cleared path, and
# from the thesis spawn it crosses 4.5 m of the world to get there; obstacle collisions were 15 of
# the 29 failures of the wide-start precise follower in 100 triangle_thesis_hold20 episodes.
# Resumed from experiments/table_5_5/runs/follower_wide_precise_from3478 (episode 4,291, with its
# replay buffer). Env otherwise follower_train's.
base: follower_train_wide_precise.yaml
name: follower_train_wide_triangle
description: follower_train_wide_precise with the slot drawn per episode from (-1, +-0.75)
config:
  slot_choices: [[-1.0, 0.75], [-1.0, -0.75]]
