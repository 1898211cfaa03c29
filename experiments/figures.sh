#!/usr/bin/env bash
# Draws the analogues of the thesis's Figs. 5.7-5.18 into docs/images from the committed training
# logs and episode records (docs/results.md shows them). usage: experiments/figures.sh [RLNAV]
set -euo pipefail
cd "$(dirname "$0")/.."
R=${1:-build/release/tools/rlnav}
I=docs/images
# Run directories of rlnav eval: `plot` reads their episodes/epNNN (records/epNNN before issue 28).
L=experiments/table_5_2/eval/leader_sac
F=experiments/table_5_3/eval/follower_sac_shield
T=experiments/table_5_5/eval/formation_sac_shield_triangle_near_slots
five() { echo "$1 --episodes 0,1,2,3,4"; }
lab="trial-1,trial-2,trial-3,trial-4,trial-5"

# Fig. 5.7 is docs/images/leader_training.png (drawn with the Table 5.2 commands of docs/results.md).
# Figs. 5.8-5.10: the leader on leader_deploy, trials 1-5
"$R" plot trajectory $(five $L) --labels $lab --out $I/leader_deploy_trajectory.png \
  --title "SAC-LSTM leader, leader_deploy trials 1-5 (Fig. 5.8)"
"$R" plot timeseries $(five $L) --labels $lab --panels x,y,theta --out $I/leader_deploy_pose.png \
  --title "Leader pose over time (Fig. 5.9)"
"$R" plot timeseries $(five $L) --labels $lab --panels v,omega --out $I/leader_deploy_velocity.png \
  --title "Leader velocities (Fig. 5.10)"
# Fig. 5.11: the shipped follower's training run
"$R" plot training experiments/table_5_3/runs/sac_sacleader_nstep3_s1/train_log.csv \
  --labels follower-seed-1 --threshold 4200 --out $I/follower_training.png \
  --title "SAC-LSTM follower training on follower_train (Fig. 5.11)"
# Figs. 5.12-5.14: leader and follower on follower_deploy, trials 1-5 (the follower inside its shield)
"$R" plot trajectory $(five $F) --labels $lab --out $I/follower_deploy_trials.png \
  --title "Leader and follower, follower_deploy trials 1-5 (Fig. 5.12)"
"$R" plot timeseries $(five $F) --labels $lab --panels x,y,theta --out $I/follower_deploy_pose.png \
  --title "Leader and follower pose over time (Fig. 5.13)"
"$R" plot timeseries $(five $F) --labels $lab --panels x_rel,y_rel,theta_rel \
  --out $I/follower_deploy_relative.png --title "Follower relative error (Fig. 5.14)"
# Figs. 5.16-5.18: the triangle (triangle_near_slots, trial 1)
"$R" plot trajectory $T --episodes 0 --labels trial-1 --out $I/triangle_trajectory.png \
  --title "Triangle formation, triangle_near_slots trial 1 (Fig. 5.16)"
"$R" plot timeseries $T --episodes 0 --labels trial-1 --panels x,y --out $I/triangle_position.png \
  --title "Triangle formation: positions over time (Fig. 5.17)"
"$R" plot timeseries $T --episodes 0 --labels trial-1 --panels x_rel,y_rel --out $I/triangle_relative.png \
  --title "Triangle formation: followers' relative errors (Fig. 5.18)"
