#!/usr/bin/env bash
# Builds rlnav's sdist and its self-contained manylinux wheel (docs/python.md, "The wheel"):
# `python -m build` makes the sdist and, from it, a linux_x86_64 wheel (scikit-build-core, in an
# isolated environment with pyproject.toml's build pins); `auditwheel repair` then copies into the
# wheel every shared library its extension and its bundled `rlnav` program link that the manylinux
# policy does not guarantee (Bullet, FCL, libccd, octomap, OpenCV's core and imgproc, yaml-cpp,
# TBB, BLAS/LAPACK, ...), renamed and found through RPATHs, and tags it manylinux_2_X.
#   scripts/build-wheel.sh [OUT]     (default dist/; prints the wheel's path last)
# Takes about 5 minutes on two cores (4 min 39 s measured: the sdist's build compiles the libraries
# afresh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh >&2
python=$(scripts/python-env.sh)
out=${1:-dist}
raw="$out/unrepaired"
rm -rf -- "$raw"
mkdir -p -- "$raw"
rm -f "$out"/rlnav-*.whl "$out"/rlnav-*.tar.gz
"$python" -m build --outdir "$raw" . >&2
"$python" -m auditwheel repair --wheel-dir "$out" "$raw"/rlnav-*-linux_x86_64.whl >&2
mv "$raw"/rlnav-*.tar.gz "$out"/
wheel=$(ls "$out"/rlnav-*manylinux*.whl)
"$python" -m auditwheel show "$wheel" >&2
echo "rlnav: $(basename "$wheel"): $(du -b "$wheel" | cut -f1) bytes; sdist $(du -b "$out"/rlnav-*.tar.gz | cut -f1) bytes" >&2
echo "$wheel"
