# follower_train_accel with SAC's target entropy lowered to -6 nats (as follower_train_precise.yaml
# does for the shipped follower): the fine-tune of the accel run once its entropy weight has risen
# to 3.5-5 (runs/sac_accel_s1; issue 23, goal 1). Env, reward and evaluation are
# follower_train_accel's.
base: follower_train_accel.yaml
name: follower_train_accel_precise
description: follower_train_accel with SAC target entropy -6 (sharper policy)
agent:
  algorithm: sac
  sac:
    target_entropy: -6.0
