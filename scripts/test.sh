#!/usr/bin/env bash
# Sets everything up, builds and runs the whole test suite; non-zero on any failure.
# Usage: scripts/test.sh [ctest args, e.g. -L io]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cd build
set +e
ctest --output-on-failure -j"$(nproc)" "$@" > ctest.log 2>&1
status=$?
set -e
# Failures in full, passes as a count; the summary lines last.
grep -v -E "^ *[0-9]+/[0-9]+ Test +#[0-9]+: .* Passed" ctest.log || true
echo "ctest: $(grep -c -E 'Test +#[0-9]+: .* Passed' ctest.log) tests passed (full log: build/ctest.log)"
exit "$status"
