# triangle_near_slots on seeds no follower was chosen by (9000 + i; the Table 5.5 trials and the 100-episode
# comparisons use 5400 + i): the check of a follower picked among training snapshots.
base: ../../../scenarios/triangle_near_slots.yaml
name: triangle_near_slots_fresh
description: triangle_near_slots, evaluation seeds 9000 + i
evaluation: {episodes: 300, seed: 9000}
