#!/usr/bin/env bash
# The README's first command: installs what is missing, builds the release preset and runs the main
# job (today: the physics fidelity report).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target rlnav
exec build/release/tools/rlnav fidelity "$@"
