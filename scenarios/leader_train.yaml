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
# The learning-free encoder until a trained LSTM model is shipped (z = the 5 nearest rows / 10 m).
encoder: {kind: nearest_rows, rows: 5, scale: 10.0}
# Table 4.4: evaluation over 10 deterministic episodes.
evaluation: {episodes: 10, seed: 4400}
