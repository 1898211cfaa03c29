# formation_train without the leader's 2 s hold: the first attempt (449 episodes, interrupted),
# kept for the record (experiments/table_5_5/runs/formation_nohold_from4290, docs/results.md;
# run as formation_train.yaml of commit 3b079c4, which had no hold).
base: formation_train.yaml
name: formation_train_nohold
description: formation_train with the leader driving off at once (triangle_thesis's schedule)
leader_policy: {kind: model, model: leader_sac.policy}
