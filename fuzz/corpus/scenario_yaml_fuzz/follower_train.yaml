# SAC-LSTM follower training (thesis Section 4.4.3, Table 4.8): the follower tracks a slot d_ref =
# 1 m behind a leader that drives through the leader's Table 4.7 world (Eq. 3.13-3.16).
# Observation Eq. 4.18, reward Eq. 4.19-4.29, success = leader parked within 0.1 m and follower
# within 0.05 m of its slot, 600 steps; follower-frame error beyond +-5 m ends the episode.
# Deployment: follower_deploy.yaml.
name: follower_train
description: Section 4.4.3 follower training behind a leader among the Table 4.7 obstacles
env: follower
config:
  leader:                    # the leader's world and start distribution (Section 4.4.2)
    world:
      workspace: {half_extent: [10, 10]}
      robots:
        - name: leader
          pose: [0, 0, 0]
          v_max: 2.0         # m/s, motor saturation on every robot (SPEC §2)
          omega_max: 4.0     # rad/s
      obstacles:             # Table 4.7
        - {center: [-4.0, 2.0], radius: 0.75, motion: linear, velocity: [0.50, 0.00]}   # 1
        - {center: [2.0, -4.0], radius: 0.50, motion: linear, velocity: [0.00, 0.25]}   # 2
        - {center: [5.0, 5.0], radius: 0.35}    # 3
        - {center: [-4.0, -2.0], radius: 0.20}  # 4
        - {center: [3.0, -3.0], radius: 0.80}   # 5
    start_radius: 9.0
    obstacle_jitter: 1.0
  # Table 4.2 robot with the SPEC §2 speed limits (m/s, rad/s)
  follower: {name: follower, radius: 0.10, mass: 1.0, inertia: 0.005, v_max: 2.0, omega_max: 4.0}
  slot: [-1.0, 0.0]          # m, leader frame: d_ref = 1 m behind (Eq. 3.13)
  max_steps: 600             # Table 4.8
  spawn_radius: 2.0          # m, follower start within this of its slot (SPEC §5)
  spawn_heading_spread: 0.7853981633974483   # rad, leader heading +- pi/4
  spawn_min_clearance: 0.5   # m
  reward:                    # Eq. 4.20-4.29
    joint_success: 5000.0
    slot_tolerance: 0.05     # m
    boundary: -2000.0
    relative_bound: 5.0      # m
    collision: -2500.0
# Both robots observe obstacles through the frozen LSTM encoder (Section 4.4.3, Eq. 4.18's z).
encoder: {kind: lstm, model: encoder.rlnn}
# The leader is the shipped trained SAC-LSTM leader in inference (Section 4.4.3: the follower
# trains behind the pre-trained leader; models/leader_sac.policy, docs/results.md Table 5.2).
# The classical artificial-potential-field leader stays as a baseline: leader_policy: {kind: apf}.
leader_policy: {kind: model, model: leader_sac.policy}
# SAC-LSTM follower (Section 4.4.3): the Table 4.3 SAC with the Table 4.8 training settings.
agent:
  algorithm: sac
  sac:
    hidden: [128, 128, 128]          # 3 x 128 ReLU, actor and both critics
    actor_learning_rate: 1.0e-4      # Adam
    critic_learning_rate: 1.0e-3
    gradient_threshold: 5.0          # global L2 norm clip per network
    tau: 0.005                       # target smoothing
    gamma: 0.99                      # not in the thesis: MATLAB's default (SPEC §7)
    initial_alpha: 1.0               # learned entropy weight
    alpha_learning_rate: 1.0e-4
    target_entropy: -2.0             # -dim(action)
training:                            # Tables 4.4, 4.8; `rlnav train` flags override each key
  max_episodes: 15000                # E_max (Table 4.8; the thesis's follower stopped at 4,200)
  batch_size: 512
  replay_capacity: 1000000
  eval_every: 50
  eval_episodes: 10
  stop_score: 4200                   # evaluation mean that stops training (SPEC §7)
evaluation: {episodes: 10, seed: 4430}
