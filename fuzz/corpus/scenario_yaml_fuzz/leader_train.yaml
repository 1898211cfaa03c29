# SAC-LSTM leader training (thesis Section 4.4.2, Table 4.6): one robot in the 20 x 20 m workspace
# (bounds +-10 m) among the five obstacles of Table 4.7, two of them moving at constant velocity.
# Observation Eq. 3.6 (pose terms + the encoder's z), reward Eq. 4.8-4.17, success = parked at the
# origin (d <= 0.1 m, |v| < 0.07 m/s, |w| < 0.1 rad/s), 300 steps. Each obstacle's start is
# jittered by U(+-1 m) per episode (SPEC §3). Deployment: leader_deploy.yaml.
name: leader_train
description: Section 4.4.2 leader training among the Table 4.7 obstacles
env: leader
config:
  world:
    workspace: {half_extent: [10, 10]}   # m, Table 4.2
    sensor: {max_rows: 10, pad_distance: 10.0}   # N_max rows, padding [0, 0, 10 m] (SPEC §4)
    robots:
      - name: leader
        pose: [0, 0, 0]      # drawn at every reset
        v_max: 2.0           # m/s, motor saturation (SPEC §2; the thesis leader's peak, Fig. 5.10)
        omega_max: 4.0       # rad/s (SPEC §2)
    obstacles:               # Table 4.7
      - {center: [-4.0, 2.0], radius: 0.75, motion: linear, velocity: [0.50, 0.00]}   # 1, horizontal
      - {center: [2.0, -4.0], radius: 0.50, motion: linear, velocity: [0.00, 0.25]}   # 2, vertical
      - {center: [5.0, 5.0], radius: 0.35}    # 3, static
      - {center: [-4.0, -2.0], radius: 0.20}  # 4, static
      - {center: [3.0, -3.0], radius: 0.80}   # 5, static
  max_steps: 300             # Table 4.6
  start_radius: 9.0          # m, bound - 1 m (Section 4.2.2)
  start_min_goal_distance: 1.0   # m
  start_min_clearance: 0.5   # m, starts closer to an obstacle are redrawn
  obstacle_jitter: 1.0       # m, U(-1, 1) per axis per episode (SPEC §3)
  reward:                    # Eq. 4.9-4.17
    park: 2000.0
    near_goal: 2.0
    collision: -1000.0
    progress: 40.0
    distance: -1.0
    proximity: -100.0
    proximity_sigma: 0.5     # m
    step: -0.5
# The obstacle encoder of Section 3.4 / 4.4.1: the LSTM (3 -> 32) over the 10 edge rows, z in R^16
# (Table 4.5), trained on the encoder_dataset.yaml collision data and frozen; the shipped model
# (models/encoder.rlnn, docs/encoder.md: 99.25 % held-out accuracy, Fig. 5.6 asks > 98 %).
encoder: {kind: lstm, model: encoder.rlnn}
# SAC-LSTM leader (Section 4.4.2): the Table 4.3 SAC with the Table 4.6 training settings.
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
training:                            # Tables 4.4, 4.6; `rlnav train` flags override each key
  max_episodes: 15000                # E_max (Table 4.6; the thesis's leader stopped at 9,500)
  batch_size: 512
  replay_capacity: 1000000
  eval_every: 50
  eval_episodes: 10
  stop_score: 1600                   # evaluation mean that stops training (SPEC §7)
# Table 4.4: evaluation over 10 deterministic episodes.
evaluation: {episodes: 10, seed: 4400}
