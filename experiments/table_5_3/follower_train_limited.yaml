# follower_train (thesis Section 4.4.3, Table 4.8) with speed limits on the follower's body.
# Without them (SPEC §2: limits off by default) random torques spin the follower up without bound
# (4 rad/s² at full command, 600-step episodes), and the quadratic velocity terms of Eq. 4.22 and
# 4.28-4.29 reach millions per episode: the first unlimited run logged episode rewards down to
# -6.8e6 (experiments/table_5_3/runs/sac_fast/train_log.csv). The APF leader of follower_deploy
# peaked at 0.60 m/s and 2.43 rad/s over the main job's 5 episodes, so a follower limited to 1 m/s
# and 4 rad/s can still catch up with and hold its slot.
base: ../../scenarios/follower_train.yaml
name: follower_train_limited
description: follower_train with v_max 1 m/s and omega_max 4 rad/s on the follower
config:
  follower: {v_max: 1.0, omega_max: 4.0}
