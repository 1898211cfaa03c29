# Triangle formation (thesis Section 5.4), followers starting near their slots: a leader and two
# followers holding (-1.0, +0.75) and (-1.0, -0.75) m in the leader frame (Figure 5.15), in the
# Table 4.7 world. Each follower starts as in `follower`: within 2 m of its slot. The thesis's own
# spawn is triangle_thesis.yaml.
name: triangle_near_slots
description: Section 5.4 triangle formation, followers spawned near their slots
env: formation
config:
  follower:
    leader:
      world:
        workspace: {half_extent: [10, 10]}
        robots:
          - name: leader
            pose: [0, 0, 0]
            v_max: 2.0       # m/s, motor saturation on every robot (SPEC §2)
            omega_max: 4.0   # rad/s
        obstacles:           # Table 4.7
          - {center: [-4.0, 2.0], radius: 0.75, motion: linear, velocity: [0.50, 0.00]}
          - {center: [2.0, -4.0], radius: 0.50, motion: linear, velocity: [0.00, 0.25]}
          - {center: [5.0, 5.0], radius: 0.35}
          - {center: [-4.0, -2.0], radius: 0.20}
          - {center: [3.0, -3.0], radius: 0.80}
    follower: {radius: 0.10, v_max: 2.0, omega_max: 4.0}   # the body of every follower
    spawn_radius: 2.0        # m
  slots: [[-1.0, 0.75], [-1.0, -0.75]]   # m, left and right follower (Section 5.4)
  spawn: near_slots
  stop_on_failure: false     # a follower that collides keeps acting; its success is false
  max_steps: 600
encoder: {kind: lstm, model: encoder.rlnn}   # the frozen LSTM encoder, as follower_train.yaml
leader_policy: {kind: model, model: leader_sac.policy}   # the trained SAC-LSTM leader (Table 5.2)
# A safety layer around each follower's policy in `rlnav run` and `rlnav eval`
# (agents::ContactShield, docs/agents.md): a 1 s prediction from the observation and the edge
# reading; an action that would bring the follower within `margin` of contact with its leader,
# within `obstacle_margin` of an obstacle's collision distance or within `bound_margin` of the
# +-5 m relative bound is replaced by the nearest one that does not. The followers share their
# planned paths (`share_paths`), so each also keeps `margin` off the other. Not part of the SAC
# agent and not used in training: `--no-shield` runs the policies alone (Table 5.5 reports both).
follower_shield:
  margin: 0.1            # m, beyond leader-follower contact (centre distance 0.2 m)
  horizon: 1.0           # s
  obstacle_margin: 0.1   # m, beyond d_min = 0.1 m
  bound_margin: 0.25     # m, inside |x_rel|, |y_rel| < 5 m
  share_paths: true      # each shield keeps off the other follower's planned path
evaluation: {episodes: 10, seed: 5400}   # Table 5.5: 10 randomized trials
