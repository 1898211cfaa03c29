# follower_deploy (thesis Section 5.3, Table 5.3) with the follower limits of
# follower_train_limited.yaml (v_max 1 m/s, omega_max 4 rad/s), to evaluate followers trained there.
base: ../../scenarios/follower_deploy.yaml
name: follower_deploy_limited
description: follower_deploy with v_max 1 m/s and omega_max 4 rad/s on the follower
config:
  follower: {v_max: 1.0, omega_max: 4.0}
