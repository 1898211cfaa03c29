# follower_train behind the leader the shipped follower was trained behind: the SAC-LSTM leader
# at its first threshold crossing (episode 1,500, eval 1697; 90 % on leader_deploy). The shipped
# models/leader_sac.policy is the same run's best agent (episode 2,350), which follower_deploy and
# the triangle scenarios drive. Reproduce the shipped follower's training with this file.
base: ../../scenarios/follower_train.yaml
name: follower_train_v1leader
description: follower_train behind the episode-1500 SAC-LSTM leader
leader_policy: {kind: model, model: ../table_5_2/leader_sac_v1_ep1500.policy}
