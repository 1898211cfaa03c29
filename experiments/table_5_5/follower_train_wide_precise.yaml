# follower_train_wide with a lower SAC target entropy (-6 nats instead of -2): a training aid for
# the slot precision of the triangle's thesis spawn (docs/results.md, Tables 5.4/5.5). Env, reward
# and spawn are follower_train_wide's; only the agent's entropy target differs. Fine-tunes the
# episode-3,478 wide follower (resume of experiments/table_5_5/runs/follower_wide_from800).
base: follower_train_wide.yaml
name: follower_train_wide_precise
description: follower_train_wide with SAC target entropy -6 (sharper policy)
agent:
  algorithm: sac
  sac:
    target_entropy: -6.0
