#!/bin/sh
# ctest's run of one fuzz target (fuzz/CMakeLists.txt): TARGET ARGS... runs TARGET over the corpus
# directories and flags in ARGS with a fresh, empty directory first, where libFuzzer writes the new
# inputs it finds. The committed seeds and regressions are only read, every run starts from the
# same inputs (its replay is fixed), and the directory is removed afterwards.
set -u
target=$1
shift
found=$(mktemp -d "${TMPDIR:-/tmp}/rlnav-fuzz-corpus.XXXXXX") || exit 1
"$target" "$found" "$@"
status=$?
rm -rf "$found"
exit $status
