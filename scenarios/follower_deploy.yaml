# Follower deployment (thesis Section 5.3, Table 5.3): follower_train.yaml's world with "changes to
# one of the moving obstacles and a decrease in the radius of a static obstacle" (SPEC §5):
# obstacle 2 of Table 4.7 moves at 0.40 m/s instead of 0.25 m/s, obstacle 5's radius is 0.60 m
# instead of 0.80 m. Everything else is inherited; the obstacle list is written out whole.
base: follower_train.yaml
name: follower_deploy
description: Section 5.3 follower deployment, obstacle 2 at 0.40 m/s, obstacle 5 radius 0.60 m
config:
  leader:
    world:
      obstacles:
        - {center: [-4.0, 2.0], radius: 0.75, motion: linear, velocity: [0.50, 0.00]}   # 1
        - {center: [2.0, -4.0], radius: 0.50, motion: linear, velocity: [0.00, 0.40]}   # 2, faster
        - {center: [5.0, 5.0], radius: 0.35}    # 3
        - {center: [-4.0, -2.0], radius: 0.20}  # 4
        - {center: [3.0, -3.0], radius: 0.60}   # 5, smaller
# Table 5.3: 20 randomized trials.
# A safety layer around each follower's policy in `rlnav run` and `rlnav eval`
# (agents::ContactShield, docs/agents.md): a 1 s prediction from the observation and the edge
# reading; an action that would bring the follower within `margin` of contact with its leader,
# within `obstacle_margin` of an obstacle's collision distance or within `bound_margin` of the
# +-5 m relative bound is replaced by the nearest one that does not. Not part of the SAC
# agent and not used in training: `--no-shield` runs the policy alone (Tables 5.3 and 5.5 report
# both).
follower_shield:
  margin: 0.1            # m, beyond leader-follower contact (centre distance 0.2 m)
  horizon: 1.0           # s
  obstacle_margin: 0.1   # m, beyond d_min = 0.1 m
  bound_margin: 0.25     # m, inside |x_rel|, |y_rel| < 5 m
evaluation: {episodes: 20, seed: 5300}
