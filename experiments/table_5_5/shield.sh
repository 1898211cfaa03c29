#!/usr/bin/env bash
# The follower shield (agents::ContactShield, the scenarios' `follower_shield`) against the
# policies alone (--no-shield): follower_deploy (Table 5.3) and the two triangle scenarios
# (Table 5.5), each on its evaluation trials, on 100 episodes (reset seeds 5300 + i and 5400 + i:
# the seeds the shield's settings were chosen on) and on 300 seeds no choice was made on (9000 + i,
# the validation/ scenario files). One line per run: success and, for the triangles, what ended
# each failed episode first (failures.py). Writes OUT/<run>/ and prints the lines.
# usage: experiments/table_5_5/shield.sh OUT   (RLNAV: default build/release/tools/rlnav)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: shield.sh OUT}
R=${RLNAV:-build/release/tools/rlnav}
V=experiments/table_5_5/validation
mkdir -p "$out"
for shield in "" "--no-shield"; do
  tag=${shield:+_noshield}
  for spec in "follower_deploy:20" "follower_deploy:100" \
    "experiments/table_5_3/validation/follower_deploy_fresh.yaml:300"; do
    s=${spec%%:*} n=${spec#*:}
    dir="$out/$(basename "$s" .yaml)_${n}${tag}"
    line=$("$R" eval "$s" --policy models/follower_sac.policy --episodes "$n" $shield --no-images \
      --out "$dir" --force 2>/dev/null | tail -1)
    echo "$(basename "$s" .yaml), $n episodes${tag:+, no shield}: $line"
  done
  for spec in "triangle_near_slots:10" "triangle_near_slots:100" "$V/triangle_near_slots_fresh.yaml:300" \
    "triangle_thesis:10" "triangle_thesis:100" "$V/triangle_thesis_hold20_fresh.yaml:300" \
    "experiments/table_5_5/triangle_thesis_hold0.yaml:100"; do
    s=${spec%%:*} n=${spec#*:}
    dir="$out/$(basename "$s" .yaml)_${n}${tag}"
    "$R" run "$s" --episodes "$n" $shield --no-images --out "$dir" --force >/dev/null 2>&1
    python3 experiments/table_5_5/failures.py "$dir"
  done
done
