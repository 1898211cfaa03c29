# formation_train_lowlr that first fills its replay buffer with the warm policy's own formation
# experience: no update for the first 30,000 env steps (training.update_after; ~150 episodes),
# so that the critics start from a buffer of this env, not from the first batch. The lowlr run
# had lost ground by episode 700 (45 % formation success on 40 triangle_thesis_hold20 episodes,
# the start: 70 %; docs/results.md).
base: formation_train_lowlr.yaml
name: formation_train_fill
description: formation_train_lowlr with 30,000 steps of the warm policy's experience before updating
training:
  update_after: 30000
