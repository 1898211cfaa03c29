# triangle_thesis_hold20 on seeds no follower was chosen by (9000 + i; the Table 5.5 trials and the 100-episode
# comparisons use 5400 + i): the check of a follower picked among training snapshots.
base: ../triangle_thesis_hold20.yaml
name: triangle_thesis_hold20_fresh
description: triangle_thesis_hold20, evaluation seeds 9000 + i
evaluation: {episodes: 300, seed: 9000}
