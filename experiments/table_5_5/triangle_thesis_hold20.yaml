# triangle_thesis with the leader standing still for the first 20 control steps (2 s) of each
# episode (leader_policy.hold_steps, agents::HoldPolicy): the followers, 4.5 m behind their
# slots, close in before the leader drives off. A spawn-aware schedule for Table 5.5.
base: ../../scenarios/triangle_thesis.yaml
name: triangle_thesis_hold20
description: triangle_thesis, leader held for 20 steps
leader_policy: {kind: model, model: leader_sac.policy, hold_steps: 20}
