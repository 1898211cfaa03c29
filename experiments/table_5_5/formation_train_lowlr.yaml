# formation_train with a 10x lower actor learning rate (1e-5): warm-started with an empty replay
# buffer, formation_train at 1e-4 lost the starting policy within 100 episodes (its best
# in-training policy: 10 % formation success on triangle_thesis_hold20, the start: 80 %;
# docs/results.md), so the actor here moves slowly while the critic learns the formation.
base: formation_train.yaml
name: formation_train_lowlr
description: formation_train with actor learning rate 1e-5
agent:
  sac:
    actor_learning_rate: 1.0e-5
