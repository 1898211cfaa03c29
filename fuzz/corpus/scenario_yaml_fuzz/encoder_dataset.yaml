# The obstacle encoder's collision dataset (thesis Section 4.4.1, Table 4.5; SPEC §6): random robot
# poses in a 10 x 10 m workspace among 1-10 random circles of radius 0.2-0.8 m; each sample is the
# (10 x 3) edge matrix of the env's own sensor (Section 3.4.1, Eq. 3.11), labelled 1 if a straight
# rollout at 0.5 m/s for 2 s comes within d_safe + r of an obstacle centre (Eq. 3.12). This is not
# an env scenario: `rlnav encoder dataset --config encoder_dataset --out data.csv` draws it (keys
# in docs/scenarios.md). models/encoder_thesis.rlnn is trained on this data; the shipped
# models/encoder.rlnn on the 200,000-sample `large` recipe (docs/encoder.md).
name: encoder_dataset
description: Section 4.4.1 collision dataset of the LSTM obstacle encoder (20,000 samples)
dataset:
  num_samples: 20000       # Section 4.4.1
  workspace_size: 10.0     # m, side of the square workspace
  min_obstacles: 1         # obstacles per sample, uniform in [min, max]
  max_obstacles: 10        # = N_max, every obstacle is a row
  min_radius: 0.2          # m, radius uniform in [min, max]
  max_radius: 0.8          # m
  robot_radius: 0.10       # m, Table 4.2; obstacles overlapping the robot are redrawn
  v_sim: 0.5               # m/s, rollout speed, omega = 0 (Eq. 3.12)
  horizon: 2.0             # s, rollout length
  rollout_dt: 0.05         # s, rollout step
  d_safe: 0.25             # m, safety margin of Eq. 3.12
  sensor: {max_rows: 10, pad_distance: 10.0}   # N_max rows, padding [0, 0, 10 m] (SPEC §4)
seed: 1                    # the 80/20 split of `rlnav encoder train` has its own seed
