#!/bin/bash
# The records of every built-in scenario, run with its default policy by the `rlnav` binary given,
# as one sha256 line per file (every episode CSV and metrics*.json): what a change that should not
# alter behaviour is checked with, by running it on the binaries built before and after it and
# comparing the lists (docs/records.md, "Fingerprints").
#
#   scripts/fingerprint-records.sh OLD/rlnav /tmp/fp-old > old.sha
#   scripts/fingerprint-records.sh build/release/tools/rlnav /tmp/fp-new > new.sha
#   diff old.sha new.sha
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 RLNAV_BINARY SCRATCH_DIR   (prints the fingerprint list)" >&2
  exit 2
fi
bin=$1
root=$2
here=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$root"
mkdir -p "$root"
for file in "$here"/scenarios/*.yaml; do
  name=$(basename "$file" .yaml)
  grep -q '^dataset:' "$file" && continue  # an encoder dataset file, not a scenario
  if ! "$bin" run "$name" --out "$root/$name" --no-images > "$root/$name.log" 2>&1; then
    echo "$0: rlnav run $name failed (its output: $root/$name.log)" >&2
    exit 1
  fi
done
cd "$root"
find . -type f \( -name '*.csv' -o -name 'metrics*.json' \) | LC_ALL=C sort | xargs sha256sum
