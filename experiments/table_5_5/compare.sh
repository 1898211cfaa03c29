#!/usr/bin/env bash
# Follower policies on the triangle scenarios and start schedules, 100 episodes each (reset seeds
# 5400 + i; the first 10 are the Table 5.5 trials): formation success and what ended each failed
# episode (failures.py), with summarize.py's Table 5.5 columns.
#
# usage: experiments/table_5_5/compare.sh OUT TAG=POLICY [TAG=POLICY ...]
#   e.g. experiments/table_5_5/compare.sh /tmp/cmp shipped=models/follower_sac.policy
# RLNAV (default build/release/tools/rlnav), EPISODES (default 100), SCENARIOS (default: the
# two shipped triangles and every file of experiments/table_5_5/schedules) and RUN_ARGS (extra
# `rlnav run` options, e.g. --no-shield for the policies without the scenarios' follower shield,
# as every comparison before Dec 15 session 8 ran) may be set.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: compare.sh OUT TAG=POLICY [TAG=POLICY ...]}
shift
rlnav=${RLNAV:-build/release/tools/rlnav}
episodes=${EPISODES:-100}
scenarios=${SCENARIOS:-"scenarios/triangle_near_slots.yaml scenarios/triangle_thesis.yaml experiments/table_5_5/triangle_thesis_hold20.yaml $(ls experiments/table_5_5/schedules/*.yaml | tr '\n' ' ')"}
mkdir -p "$out"
for spec in "$@"; do
  tag=${spec%%=*}
  policy=${spec#*=}
  for s in $scenarios; do
    dir="$out/${tag}_$(basename "$s" .yaml)"
    # shellcheck disable=SC2086  # RUN_ARGS is a list of options
    if ! log=$("$rlnav" run "$s" --policy "$policy" --episodes "$episodes" --no-images \
      ${RUN_ARGS:-} --out "$dir" --force 2>&1); then
      echo "$log" >&2
      exit 1
    fi
    python3 experiments/table_5_5/failures.py "$dir"
  done
done
