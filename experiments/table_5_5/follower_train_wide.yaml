# A follower for the triangle's thesis spawn (Section 5.4): follower_train with starts anywhere
# within 4.5 m of the slot (follower_train: 2 m), so that the thesis preset's 4.5 m start error is
# inside the training distribution. Fine-tuned from the Table 5.3 follower's episode-800
# checkpoint (a spawn-aware schedule: near starts first, then wide ones).
base: ../../scenarios/follower_train.yaml
name: follower_train_wide
description: follower_train with the follower spawned within 4.5 m of its slot
config:
  spawn_radius: 4.5
