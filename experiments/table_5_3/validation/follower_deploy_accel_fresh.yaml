# follower_deploy_accel on the seeds no choice was made on (9000 + i), as follower_deploy_fresh.yaml
# for the shipped follower: the accel follower's snapshot was chosen on 5300-5399.
base: ../follower_deploy_accel.yaml
name: follower_deploy_accel_fresh
description: follower_deploy_accel, evaluation seeds 9000 + i
evaluation: {episodes: 300, seed: 9000}
