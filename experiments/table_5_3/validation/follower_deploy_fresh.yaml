# follower_deploy on seeds no choice was made on (9000 + i; the 20 trials use 5300 + i and the
# 100-episode figures 5300-5399, on which the follower shield's margin was chosen).
base: ../../../scenarios/follower_deploy.yaml
name: follower_deploy_fresh
description: follower_deploy, evaluation seeds 9000 + i
evaluation: {episodes: 300, seed: 9000}
