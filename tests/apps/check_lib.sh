# Sourced by the command-line tests (cli, kill_resume, write_errors): counters and check().
failures=0 passed=0
check() {  # check NAME CONDITION...
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else echo "FAILED: $name"; failures=$((failures + 1)); fi
}
