# triangle_near_slots with a start schedule: the leader waits at rest until both followers are
# within 0.2 m of their slots, for at most 50 control steps (FormationConfig::leader_wait_*).
base: ../../../scenarios/triangle_near_slots.yaml
name: triangle_near_slots_wait02_50
description: triangle_near_slots, the leader waits (followers within 0.2 m, at most 50 steps)
config: {leader_wait_max_steps: 50, leader_wait_slot_error: 0.2}
