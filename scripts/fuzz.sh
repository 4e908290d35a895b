#!/usr/bin/env bash
# Builds the readers' libFuzzer targets (ASan + UBSan, clang) into build-fuzz/ and runs each for
# SECONDS (default 60) on its corpus: the checked-in seeds (tests/fuzz/corpus/<target>/), plus,
# when present, the shared DDC files and assimp-testmodels' BVH files (copied into the working
# corpus, never into the project). Prints executions, coverage and findings per target; fails on
# any crash, leak, sanitizer report or input slower than 1 s. Findings: build-fuzz/findings/.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (installs clang-14 and libfuzzer-14-dev).
# FUZZ_SEED=N makes runs repeatable (default 0: random); FUZZ_SKIP="a b" leaves targets out;
# FUZZ_RUNS=N stops each target after N executions instead (SECONDS is then the time cap).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
scripts/setup.sh --sanitized  # clang-14, libFuzzer; configures build-fuzz/
cmake --build build-fuzz --target fuzzers -j"$(nproc)" >> build-fuzz.log 2>&1 ||
  { tail -30 build-fuzz.log; exit 1; }

shared=../shared/data/ddc
models=/usr/share/assimp/models
# Extra seeds per target from data beside the project (small files only: libFuzzer's -max_len).
extra_seeds() {
  case "$1" in
    skeletool_skeleton) echo "$shared/ddc.skeleton" ;;
    skeletool_motion) echo "$shared/ddc.motion" ;;
    bvh) echo "$models/BVH/Boxing_Toes.bvh" ;;
    obj) echo "$shared/ddc_graph.obj" ;;
    retarget_map) ls datasets/retarget/*.json ;;
  esac
}

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in tests/fuzz/*_fuzzer.cc; do
    t=$(basename "$f" _fuzzer.cc)
    case " ${FUZZ_SKIP:-} " in *" $t "*) echo "fuzz: skipping $t (FUZZ_SKIP)" ;; *) targets+=("$t") ;; esac
  done
fi
mkdir -p build-fuzz/findings
status=0
printf "%-22s %12s %8s %8s  %s\n" target executions cov ft result
for t in "${targets[@]}"; do
  corpus=build-fuzz/corpus/$t
  mkdir -p "$corpus"
  [ -d "tests/fuzz/corpus/$t" ] && cp -n tests/fuzz/corpus/"$t"/* "$corpus"/ 2> /dev/null || true
  for f in $(extra_seeds "$t"); do [ -f "$f" ] && cp -n "$f" "$corpus/" 2> /dev/null || true; done
  log=build-fuzz/findings/$t.log
  : > "$log"
  # A timeout on a busy machine can be starvation, not a slow input: its input is rerun alone,
  # and when it runs in under a second the fuzzer goes on (a new seed, the remaining runs and
  # time), up to 10 times; the rerun times are in the log.
  runs=0 starved=0 rc=0
  started=$SECONDS
  while :; do
    left=$((seconds - (SECONDS - started)))
    [ $left -lt 1 ] && break
    remaining=""
    [ -n "${FUZZ_RUNS:-}" ] && remaining=$((FUZZ_RUNS - runs))
    [ -n "$remaining" ] && [ "$remaining" -le 0 ] && break
    part=build-fuzz/findings/$t.part.log
    set +e
    LSAN_OPTIONS=suppressions=$PWD/tests/sanitizer/lsan_suppressions.txt:print_suppressions=0 \
      ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "build-fuzz/bin/${t}_fuzzer" "$corpus" -max_total_time="$left" ${remaining:+-runs=$remaining} -timeout=1 \
      -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -seed="$(( ${FUZZ_SEED:-0} + starved ))" \
      -artifact_prefix="build-fuzz/findings/${t}-" > "$part" 2>&1
    rc=$?
    set -e
    cat "$part" >> "$log"
    done_runs=$(grep -o "stat::number_of_executed_units: *[0-9]*" "$part" | grep -o "[0-9]*$" || echo 0)
    runs=$((runs + ${done_runs:-0}))
    [ $rc -eq 0 ] && break
    artifact=$(grep -o "Test unit written to [^ ]*timeout-[0-9a-f]*" "$part" | awk '{print $NF}' | tail -1)
    [ -z "$artifact" ] || [ $starved -ge 10 ] && break
    rerun_start=$(date +%s%N)
    for i in 1 2 3; do "build-fuzz/bin/${t}_fuzzer" "$artifact" -timeout=1 >> "$log" 2>&1 || break 2; done
    echo "fuzz: $artifact reran 3 times alone in $(( ($(date +%s%N) - rerun_start) / 1000000 )) ms: starvation, going on" >> "$log"
    rm -f "$artifact"
    starved=$((starved + 1))
    rc=0
  done
  rm -f build-fuzz/findings/$t.part.log
  cov=$(grep -E "^#[0-9]+" "$log" | tail -1 | grep -o "cov: [0-9]*" | grep -o "[0-9]*" || echo -)
  ft=$(grep -E "^#[0-9]+" "$log" | tail -1 | grep -o "ft: [0-9]*" | grep -o "[0-9]*" || echo -)
  result=ok
  [ $starved -gt 0 ] && result="ok ($starved starved timeouts rerun under 1 s)"
  if [ $rc -ne 0 ]; then
    result="FINDING (rc $rc): $(grep -m1 -E "ERROR|runtime error|Timeout|deadly signal" "$log" | cut -c1-100)"
    status=1
  fi
  printf "%-22s %12s %8s %8s  %s\n" "$t" "${runs:-0}" "$cov" "$ft" "$result"
done
exit $status
