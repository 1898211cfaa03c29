# Triangle formation as the thesis ran it (Section 5.4, Tables 5.4-5.5): the two followers start
# close together, about 6 m from the leader ("the follower agents were initialized close together,
# while the leader agent was spawned nearly 6 m further away"), which the thesis blames for its
# 0 % success. Same world and slots as triangle_near_slots.yaml.
base: triangle_near_slots.yaml
name: triangle_thesis
description: Section 5.4 triangle formation with the thesis's spawn (followers together, 6 m away)
config:
  spawn: thesis
  thesis_spawn_distance: 6.0   # m, leader to the followers' cluster centre
  thesis_spawn_spacing: 0.6    # m, between the two followers
