name: "triangle_thesis"
description: "Section 5.4 triangle formation with the thesis's spawn (followers together, 6 m away)"
env: formation
config:
  follower:
    leader:
      world:
        physics:
          control_dt: 0.1
          substeps: 10
          obstacle_substep_sync: false
        workspace:
          half_extent: [10, 10]
        sensor:
          max_rows: 10
          pad_distance: 10
          range: .inf
          robots_as_obstacles: false
        robots:
          - name: "leader"
            pose: [0, 0, 0]
            mass: 1
            inertia: 0.005
            radius: 0.1
            force_max: 1
            torque_max: 0.02
            v_max: 2
            omega_max: 4
            v0: 0
            omega0: 0
        obstacles:
          - {shape: circle, center: [-4, 2], radius: 0.75, motion: linear, velocity: [0.5, 0]}
          - {shape: circle, center: [2, -4], radius: 0.5, motion: linear, velocity: [0, 0.25]}
          - {shape: circle, center: [5, 5], radius: 0.35, motion: static}
          - {shape: circle, center: [-4, -2], radius: 0.2, motion: static}
          - {shape: circle, center: [3, -3], radius: 0.8, motion: static}
      start_radius: 9
      start_min_goal_distance: 1
      start_min_clearance: 0.5
      obstacle_jitter: 1
      reward:
        collision_distance: 0.1
    follower:
      mass: 1
      inertia: 0.005
      radius: 0.1
      force_max: 1
      torque_max: 0.02
      v_max: 2
      omega_max: 4
      v0: 0
      omega0: 0
    spawn_radius: 2
    spawn_heading_spread: 0.785398163397448
    spawn_min_clearance: 0.5
    reward:
      joint_success: 5000
      leader_tolerance: 0.1
      slot_tolerance: 0.05
      boundary: -2000
      relative_bound: 5
      collision: -2500
      collision_distance: 0.1
      velocity_match_v: -2
      velocity_match_omega: -0.5
      progress: 10
      distance: -1
      lateral: -5
      in_zone: 2
      aligned: 1
      aligned_y: 0.02
      proximity: -100
      proximity_sigma: 0.5
      proximity_range: 1.5
      orientation: -2
      velocity: -0.1
      angular: -0.1
  slots: [[-1, 0.75], [-1, -0.75]]
  spawn: thesis
  thesis_spawn_behind: 4.5
  thesis_spawn_spacing: 0.6
  thesis_spawn_heading_spread: 0.39269908169872414
  stop_on_failure: false
  max_steps: 600
  leader_wait_max_steps: 0
  leader_wait_slot_error: 0.5
  leader_agent: false
  leader_reward:
    park: 2000
    near_goal: 2
    goal_tolerance: 0.1
    park_v: 0.07
    park_omega: 0.1
    collision: -1000
    collision_distance: 0.1
    progress: 40
    distance: -1
    velocity: -1
    angular: -0.1
    effort: -0.1
    proximity: -100
    proximity_sigma: 0.5
    proximity_range: 1.5
    step: -0.5
encoder:
  kind: lstm
  model: encoder.rlnn
leader_policy:
  kind: model
  model: leader_sac.policy
  hold_steps: 20
follower_shield:
  margin: 0.1
  horizon: 1
  rollout_dt: 0.05
  range: 3
  avoid_obstacles: true
  obstacle_margin: 0.1
  bound_margin: 0.25
  share_paths: true
agent:
  algorithm: sac
  sac:
    hidden: [128, 128, 128]
    actor_learning_rate: 1e-04
    critic_learning_rate: 0.001
    gradient_threshold: 5
    tau: 0.005
    gamma: 0.99
    initial_alpha: 1
    alpha_learning_rate: 1e-04
    target_entropy: -2
    log_std_min: -20
    log_std_max: 2
  td3:
    hidden: [128, 128, 128]
    actor_learning_rate: 1e-04
    critic_learning_rate: 0.001
    gradient_threshold: 5
    tau: 0.005
    gamma: 0.99
    target_noise: 0.2
    target_noise_clip: 0.5
    policy_delay: 2
    exploration:
      mean: 0
      sigma: 0.1
      theta: 0.15
      dt: 0.1
  ddpg:
    hidden: [128, 128, 128]
    actor_learning_rate: 1e-04
    critic_learning_rate: 0.001
    gradient_threshold: 5
    tau: 0.005
    gamma: 0.99
    exploration_std: 0.1
training:
  max_episodes: 10000
  batch_size: 512
  warmup_actions: 512
  update_after: 0
  update_every: 1
  updates_per_round: 1
  update_threads: 1
  curriculum_episodes: 0
  curriculum_start_radius: 2
  n_step: 1
  eval_every: 50
  eval_episodes: 10
  checkpoint_every: 50
  checkpoint_replay: true
  max_wall_seconds: 0
  replay_capacity: 1000000
  seed: 1
  eval_seed: 1000000
evaluation:
  episodes: 10
  seed: 5400
  seeds: []
