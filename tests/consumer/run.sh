#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, then configures, builds and runs the consumer
# programs: a World check, an episode recorded with rlnav::eval, and the README's example (which
# must reach the goal, and print the line the README shows).
set -euo pipefail
build_dir=$1
work=$2
src=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release -DRLNAV_EXAMPLES_DIR="$src/../../examples" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer"
"$work/build/record"
# The README prints what the example prints: the line must stand there word for word.
printed=$("$work/build/navigate")
echo "$printed"
if ! grep -qF "It prints \`$printed\`." "$src/../../README.md"; then
  echo "README.md does not show the example's output: it prints '$printed'" >&2
  exit 1
fi
