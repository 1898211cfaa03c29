# follower_train with a lower SAC target entropy (-6 nats instead of -dim(action) = -2): a training
# aid for the deployment tracking error (docs/results.md, Table 5.3). The env, its reward and its
# evaluation are follower_train's; only the agent's entropy target differs. Used to fine-tune the
# episode-2,900 follower (resume of experiments/table_5_3/runs/sac_sacleader_nstep3_s1).
base: ../../scenarios/follower_train.yaml
name: follower_train_precise
description: follower_train with SAC target entropy -6 (sharper policy)
agent:
  algorithm: sac
  sac:
    target_entropy: -6.0
