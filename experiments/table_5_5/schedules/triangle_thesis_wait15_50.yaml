# triangle_thesis with a spawn-aware start: the leader waits at rest until both followers are
# within 1.5 m of their slots, for at most 50 control steps (FormationConfig::leader_wait_*).
base: ../../../scenarios/triangle_thesis.yaml
name: triangle_thesis_wait15_50
description: triangle_thesis, the leader waits (followers within 1.5 m, at most 50 steps)
config: {leader_wait_max_steps: 50, leader_wait_slot_error: 1.5}
