# Triangle formation as the thesis ran it (Section 5.4, Tables 5.4-5.5): the two followers start
# close together, about 6 m from the leader ("the follower agents were initialized close together,
# while the leader agent was spawned nearly 6 m further away"), which the thesis blames for its
# 0 % success. Here (SPEC §5) they start side by side 0.6 m apart, each on its own slot's side,
# 4.5 m behind the slots (about 5.5 m from the leader), so that every start is inside the +-5 m
# relative bound. Same world and slots as triangle_near_slots.yaml, and its follower shield.
# A spawn-aware schedule: the leader stands still for its first 20 steps (2 s) while the followers
# close in. Without it a leader turning in its first 0.6 s swings a follower 5.5 m away past the
# +-5 m bound before any follower can react (docs/results.md, Tables 5.4/5.5);
# experiments/table_5_5/triangle_thesis_hold0.yaml is the unheld start.
base: triangle_near_slots.yaml
name: triangle_thesis
description: Section 5.4 triangle formation with the thesis's spawn (followers together, 6 m away)
config:
  spawn: thesis
  thesis_spawn_behind: 4.5     # m, the followers' row behind the slots (leader frame)
  thesis_spawn_spacing: 0.6    # m, between the two followers
  thesis_spawn_heading_spread: 0.39269908169872414   # rad, leader heading +- pi/8
leader_policy: {kind: model, model: leader_sac.policy, hold_steps: 20}   # held 2 s, then Table 5.2's
