#!/usr/bin/env bash
# The wheel as a pip user gets it (docs/python.md, "The wheel"): builds the sdist and the manylinux
# wheel (scripts/build-wheel.sh), installs the wheel with its test and distributed extras into a
# fresh venv, and checks it there with every library of this machine that the build linked hidden
# (scripts/check_wheel.py: ldd of each ELF file, `rlnav run`, then the whole Python suite against
# the installed package). Needs root for the mount namespace that hides them (--no-hide: without).
# About 8 minutes on two cores (8 min 18 s measured); outside the CI's 35-minute budget (README).
#   scripts/test-wheel.sh [DIST] [--no-hide]
set -euo pipefail
cd "$(dirname "$0")/.."
dist=dist
if [[ $# -gt 0 && $1 != -* ]]; then
  dist=$1
  shift
fi
python=$(scripts/python-env.sh)
wheel=$(scripts/build-wheel.sh "$dist" | tail -1)
tag=$(basename "$wheel" | sed -E 's/.*-(manylinux_[0-9]+_[0-9]+)_x86_64.*/\1/')
work=$(mktemp -d "${TMPDIR:-/tmp}/rlnav-wheel.XXXXXX")
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --disable-pip-version-check -q "$wheel[test,distributed]"
echo "rlnav: installed $(basename "$wheel") into a fresh venv: $(du -sb "$work/venv/lib/python3"*/site-packages/rlnav "$work/venv/lib/python3"*/site-packages/rlnav.libs | awk '{s+=$1} END {print s}') bytes"
"$python" scripts/check_wheel.py --venv "$work/venv" --unrepaired "$dist"/unrepaired/rlnav-*.whl \
  --tag "$tag" "$@"
