#!/usr/bin/env bash
# Builds and runs the binding-overhead benchmark with the repository's venv (scripts/test.sh makes
# it) and writes bench/results/python_binding.csv. Usage: bench/python_binding/run.sh [PYTHON]
set -euo pipefail
cd "$(dirname "$0")/../.."
python=${1:-.venv/bin/python}
build=build/python_binding_bench
cmake -S bench/python_binding -B "$build" -G Ninja -DPython_EXECUTABLE="$(cd "$(dirname "$python")" && pwd)/$(basename "$python")" >/dev/null
cmake --build "$build"
"$python" bench/python_binding/run.py "$build" bench/results/python_binding.csv
