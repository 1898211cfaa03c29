# triangle_thesis with a spawn-aware start: the leader waits at rest until both followers are
# within 0.2 m of their slots, for at most 150 control steps (FormationConfig::leader_wait_*).
base: ../../../scenarios/triangle_thesis.yaml
name: triangle_thesis_wait02_150
description: triangle_thesis, the leader waits (followers within 0.2 m, at most 150 steps)
config: {leader_wait_max_steps: 150, leader_wait_slot_error: 0.2}
