#!/usr/bin/env bash
# Sets everything up, builds and runs the whole test suite; non-zero on any failure.
# Usage: scripts/test.sh [--sanitize=address,undefined|thread] [--layers=a,b,...] [ctest args]
#
# --sanitize builds the library layers' test programs into their own folder and runs them under
# the sanitizers, without the Release build:
#   address,undefined: build-fuzz/ (clang-14, shared with scripts/fuzz.sh); every layer but learn,
#     whose LibTorch tests run in the Release suite;
#   thread: build-tsan/ (gcc); the parallel parts: losses (the batch evaluation pool), synth (its
#     frame threads), solve (mvbl); OpenMP and OpenBLAS run one thread (not instrumented).
# --layers picks a subset of those layers (CI: the readers' layers, see .ci/run). The tests
# named in tests/sanitizer_slow_tests.txt (minutes each under ASan) are left out.
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize="" layers_flag=""
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize=*) sanitize=${1#--sanitize=} ;;
    --layers=*) layers_flag=${1#--layers=} ;;
    *) break ;;
  esac
  shift
done

if [ -z "$sanitize" ]; then
  scripts/setup.sh
  dir=build
else
  case "$sanitize" in
    address,undefined | undefined,address)
      scripts/setup.sh --sanitized
      dir=build-fuzz
      layers=(core model io layers render losses synth solve eval)
      export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1
      export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
      export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizer/lsan_suppressions.txt:print_suppressions=0
      ;;
    thread)
      scripts/setup.sh --packages
      dir=build-tsan
      cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDEEPCAP_SANITIZE=thread \
        > "$dir.log" 2>&1 || { tail -30 "$dir.log"; exit 1; }
      layers=(losses synth solve)
      export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizer/tsan_suppressions.txt
      export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
      ;;
    *)
      echo "test.sh: --sanitize=$sanitize: expected address,undefined or thread" >&2
      exit 2
      ;;
  esac
  [ -n "$layers_flag" ] && IFS=, read -r -a layers <<< "$layers_flag"
  targets=()
  for layer in "${layers[@]}"; do targets+=("${layer}_tests"); done
  echo "test.sh: building ${targets[*]} with -fsanitize=$sanitize in $dir/"
  cmake --build "$dir" --target "${targets[@]}" -j"$(nproc)" >> "$dir.log" 2>&1 ||
    { tail -50 "$dir.log"; exit 1; }
  slow=$(sed -e 's/#.*//' -e 's/ *$//' -e '/^$/d' tests/sanitizer_slow_tests.txt | paste -sd'|')
  set -- -L "^($(IFS='|'; echo "${layers[*]}"))\$" -E "_NOT_BUILT|$slow" --timeout 900 "$@"
fi

cd "$dir"
set +e
ctest --output-on-failure -j"$(nproc)" "$@" > ctest.log 2>&1
status=$?
set -e
# Failures in full, passes as a count; the summary lines last.
grep -v -E "^ *[0-9]+/[0-9]+ Test +#[0-9]+: .* Passed" ctest.log || true
echo "ctest${sanitize:+ ($sanitize)}: $(grep -c -E 'Test +#[0-9]+: .* Passed' ctest.log) tests passed (full log: $dir/ctest.log)"
exit "$status"
