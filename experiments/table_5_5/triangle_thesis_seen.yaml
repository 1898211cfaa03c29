# triangle_thesis with the followers (and the leader) in every robot's edge matrix
# (world.sensor.robots_as_obstacles): each follower's encoder sees the other robots, and their
# clearance counts in d_min (and so in r_prox). The losing or winning alternative of Table 5.5.
base: ../../scenarios/triangle_thesis.yaml
name: triangle_thesis_seen
description: triangle_thesis with robots_as_obstacles
config:
  follower:
    leader:
      world:
        sensor: {robots_as_obstacles: true}
