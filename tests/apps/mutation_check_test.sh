#!/usr/bin/env bash
# Issue 15's bar, quick form: every reader in lib/io fed mutated inputs (truncation, byte flips,
# huge/NaN/negative values, wrong counts, wrong JSON types, deep nesting, non-UTF-8, empty and
# duplicated content) through the deepcap command that reads it: no crash, no hang and no
# silently accepted invalid file. A fixed seed, so a failure reproduces with the same command.
# Failing inputs are kept under $MUTATION_CHECK_OUT (default /tmp/deepcap_mutation_check).
# Usage: mutation_check_test.sh BIN SHARED_DIR
set -u
bin=$1 shared=$2
here=$(cd "$(dirname "$0")/../.." && pwd)
if [ ! -f "$shared/data/ddc/ddc.character" ]; then
  echo "skipped: ../shared absent"
  exit 0
fi
out=${MUTATION_CHECK_OUT:-${TMPDIR:-/tmp}/deepcap_mutation_check}
python3 "$here/scripts/mutation_check.py" --quick --seed=15 --bin="$bin" --shared="$shared" \
  --out="$out"
