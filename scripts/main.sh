#!/usr/bin/env bash
# The README's first command: installs what is missing, builds the release preset and runs the main
# job: `rlnav run follower_deploy` (thesis Section 5.3) for a handful of episodes with the best
# policies available, writing the episode records, the trajectory and time-series images and the
# metrics under runs/follower_deploy-<time>/, and printing the metrics table. Extra arguments go
# to `rlnav run` (e.g. --episodes 20 for the thesis's Table 5.3 protocol, --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target rlnav
exec build/release/tools/rlnav run follower_deploy --episodes 5 "$@"
