# Trains the triangle's follower inside the formation (Section 5.4, Table 5.5; issue 10's "a
# follower trained in the formation env with K followers"): in each episode one of the two
# followers learns (rlnav::OneLearnerEnv picks reset seed % 2) while the other acts with the
# frozen partner policy, behind the shipped SAC-LSTM leader, from the thesis spawn. A follower's
# collision or boundary exit ends its episode here (stop_on_failure: true, as in follower_train);
# the deployment scenario triangle_thesis keeps stop_on_failure: false. Env and rewards are
# otherwise triangle_thesis's, with the leader held for the first 20 control steps (2 s;
# leader_policy.hold_steps, a spawn-aware schedule): without it about 4 in 10 thesis spawns put a
# follower past the +-5 m relative bound within 0.6 s of the start whatever it does (the leader's
# first turn swings a slot 5.5 m away by more than the 0.5 m margin; formation_train_nohold.yaml,
# docs/results.md).
#
# Started from the wide-start precise follower (rlnav train --warm-start with the checkpoint of
# experiments/table_5_5/runs/follower_wide_precise_from3478, episode 4,290), whose policy is
# also the partner; agent settings as follower_train_wide_precise.yaml.
base: ../../scenarios/triangle_thesis.yaml
name: formation_train
description: triangle_thesis follower trained in the formation, one learner per episode among partners
config:
  stop_on_failure: true
leader_policy: {kind: model, model: leader_sac.policy, hold_steps: 20}
agent:
  algorithm: sac
  sac:
    hidden: [128, 128, 128]
    actor_learning_rate: 1.0e-4
    critic_learning_rate: 1.0e-3
    gradient_threshold: 5.0
    tau: 0.005
    gamma: 0.99
    initial_alpha: 1.0
    alpha_learning_rate: 1.0e-4
    target_entropy: -6.0             # follower_train_wide_precise's
training:
  max_episodes: 15000
  batch_size: 128                    # as the follower fine-tunes (--batch 128)
  n_step: 3                          # as the follower fine-tunes (--n-step 3)
  warmup_actions: 0                  # warm-started: the policy acts from the first step
  replay_capacity: 1000000
  eval_every: 50
  eval_episodes: 10                  # seeds 1000000.. : the learner alternates between followers
  stop_score: 1.0e9                  # no thesis threshold for the formation: stopped by hand
  partner_policy: follower_wide_precise_ep4290.policy
evaluation: {episodes: 10, seed: 5400}
