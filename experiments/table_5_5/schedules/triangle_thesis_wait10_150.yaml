# triangle_thesis with a spawn-aware start: the leader waits at rest until both followers are
# within 1.0 m of their slots, for at most 150 control steps (FormationConfig::leader_wait_*).
base: ../../../scenarios/triangle_thesis.yaml
name: triangle_thesis_wait10_150
description: triangle_thesis, the leader waits (followers within 1.0 m, at most 150 steps)
config: {leader_wait_max_steps: 150, leader_wait_slot_error: 1.0}
