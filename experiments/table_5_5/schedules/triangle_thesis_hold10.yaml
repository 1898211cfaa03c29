# triangle_thesis with the leader held still for its first 10 control steps (leader_policy.hold_steps).
base: ../../../scenarios/triangle_thesis.yaml
name: triangle_thesis_hold10
description: triangle_thesis, leader held for 10 steps
leader_policy: {kind: model, model: leader_sac.policy, hold_steps: 10}
