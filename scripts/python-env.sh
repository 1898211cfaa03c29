#!/usr/bin/env bash
# Makes the Python environment the tests and benchmarks use: a venv at .venv (Debian's python3;
# PEP 668 forbids installing into the system Python) with the pinned packages of
# python/requirements-dev.txt. Idempotent: the venv is made once, and pip runs again only when the
# requirements file changed. Prints the venv's python.
set -euo pipefail
cd "$(dirname "$0")/.."
req=python/requirements-dev.txt
stamp=.venv/.rlnav-requirements
if ! .venv/bin/python -c 'import sys; sys.exit(sys.version_info[:2] < (3, 11))' 2>/dev/null; then
  rm -rf .venv
  /usr/bin/python3 -m venv .venv
fi
if ! cmp -s "$req" "$stamp"; then
  echo "rlnav: installing the Python packages of $req into .venv" >&2
  .venv/bin/pip install --disable-pip-version-check -q -r "$req" >&2
  cp "$req" "$stamp"
fi
echo "$PWD/.venv/bin/python"
