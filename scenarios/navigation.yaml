# Baseline navigation (thesis Section 4.3; results in Section 5.1, Table 5.1): one unicycle robot in
# an obstacle-free 5 x 5 m workspace (terminal bounds +-2.5 m, Section 4.3.2) drives to the goal at
# the origin. Observation Eq. 3.5, reward Eq. 4.1-4.7 (Table 4.3 weights), success d <= 0.1 m,
# 300 steps of 0.1 s (Table 4.4). Keys, units and defaults: docs/scenarios.md.
name: navigation
description: Section 4.3 DDPG/TD3/SAC baseline, obstacle-free 5 x 5 m, goal at the origin
env: navigation
config:
  world:
    physics: {control_dt: 0.1, substeps: 10}   # s; Table 4.2 (10 Hz), 0.01 s Bullet steps
    workspace: {half_extent: [2.5, 2.5]}       # m, Section 4.3.2
    robots:
      - name: robot
        pose: [0, 0, 0]      # drawn at every reset (uniform in start_radius, heading uniform)
        mass: 1.0            # kg, Table 4.2
        inertia: 0.005       # kg m^2
        radius: 0.10         # m
        v_max: 2.0           # m/s, motor saturation (SPEC §2, amended Dec 24, 2026: as every env)
        omega_max: 4.0       # rad/s
  max_steps: 300             # Table 4.4
  start_radius: 2.0          # m, bound - 0.5 m (Section 4.2.2)
  start_min_goal_distance: 1.0   # m
  reward:                    # Eq. 4.1-4.6
    success: 500.0           # r_s, d <= goal_tolerance
    goal_tolerance: 0.1      # m
    boundary: -100.0         # r_c
    progress: 20.0           # r_p = 20 (d_{t-1} - d_t)
    distance: -0.1           # r_d = -0.1 d_t
    velocity: -1.0           # r_v = -v^2 exp(-0.5 d^2)
    angular: -0.1            # r_w = -0.1 w^2
# Agents (Section 3.3, Table 4.3): `rlnav train navigation` trains `algorithm` (--algo overrides);
# Table 5.1 trains all three with these settings.
agent:
  algorithm: sac
  sac:                               # Section 3.3.3
    hidden: [128, 128, 128]          # 3 x 128 ReLU, actor and both critics
    actor_learning_rate: 1.0e-4      # Adam
    critic_learning_rate: 1.0e-3
    gradient_threshold: 5.0          # global L2 norm clip per network
    tau: 0.005                       # target smoothing
    gamma: 0.99                      # not in the thesis: MATLAB's default (SPEC §7)
    initial_alpha: 1.0               # learned entropy weight
    alpha_learning_rate: 1.0e-4
    target_entropy: -2.0             # -dim(action)
  td3:                               # Section 3.3.2
    hidden: [128, 128, 128]
    actor_learning_rate: 1.0e-4
    critic_learning_rate: 1.0e-3
    gradient_threshold: 5.0
    tau: 0.005
    gamma: 0.99
    exploration: {sigma: 0.1, theta: 0.15, dt: 0.1}   # Ornstein-Uhlenbeck action noise
    target_noise: 0.2                # target policy smoothing, clipped at +-0.5
    target_noise_clip: 0.5
    policy_delay: 2                  # critic updates per actor update
  ddpg:                              # Section 3.3.1
    hidden: [128, 128, 128]
    actor_learning_rate: 1.0e-4
    critic_learning_rate: 1.0e-3
    gradient_threshold: 5.0
    tau: 0.005
    gamma: 0.99
    exploration_std: 0.1             # Gaussian action noise
# Training management (Table 4.4; `rlnav train` flags override each key). The stop threshold and
# the running-average window are left to Table 4.4's per-algorithm values: DDPG/TD3 495 over a
# window of 50, SAC 505 over 100 (set stop_score / average_window to change them).
training:
  max_episodes: 10000                # E_max
  batch_size: 512                    # Table 4.3
  replay_capacity: 1000000           # Table 4.3
  warmup_actions: 512                # uniform random actions before the policy acts (SPEC §7)
  update_every: 1                    # env steps between update rounds
  updates_per_round: 1
  eval_every: 50                     # episodes between evaluations
  eval_episodes: 10                  # deterministic episodes per evaluation
  seed: 1
# Table 5.1: 10 trials from starts not seen in training. The thesis does not list them; these are
# 10 poses on the 1.8 m circle, 36 degrees apart, each heading 90 degrees off the goal direction,
# so that every controller has to turn before it can drive in.
evaluation:
  episodes: 10
  seed: 5100
  starts:
    - [1.7119, 0.5562, 0.3142]
    - [1.0580, 1.4562, 0.9425]
    - [0.0000, 1.8000, 1.5708]
    - [-1.0580, 1.4562, 2.1991]
    - [-1.7119, 0.5562, 2.8274]
    - [-1.7119, -0.5562, -2.8274]
    - [-1.0580, -1.4562, -2.1991]
    - [0.0000, -1.8000, -1.5708]
    - [1.0580, -1.4562, -0.9425]
    - [1.7119, -0.5562, -0.3142]
