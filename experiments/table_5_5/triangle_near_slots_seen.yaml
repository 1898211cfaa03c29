# triangle_near_slots with the followers (and the leader) in every robot's edge matrix
# (world.sensor.robots_as_obstacles): each follower's encoder sees the other robots, and their
# clearance counts in d_min (and so in r_prox). The losing or winning alternative of Table 5.5.
base: ../../scenarios/triangle_near_slots.yaml
name: triangle_near_slots_seen
description: triangle_near_slots with robots_as_obstacles
config:
  follower:
    leader:
      world:
        sensor: {robots_as_obstacles: true}
