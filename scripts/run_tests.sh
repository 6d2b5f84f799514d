#!/usr/bin/env bash
# Every test: the linter (pyflakes3), unit tests (no master), integration tests through the
# programs, and every rostest in test/rostest. Exits non-zero if any fails; catkin_make run_tests
# would not. Prints each tier's wall time ("=== unit: 41.2 s") and, at the end, all of them.
# Usage: scripts/run_tests.sh [--fast | rostest-name-filter]
#   --fast                 lint and unit tests only (no master, about a minute; make test-fast)
#   rostest-name-filter    only the rostests whose name contains it (no lint, unit or integration)
set -u
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
fast=false; filter=
case "${1:-}" in
  --fast) fast=true ;;
  -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  -*) echo "run_tests.sh: unknown option $1 (valid: --fast, or a rostest name filter)" >&2; exit 2 ;;
  *) filter=${1:-} ;;
esac
set --   # catkin's setup reads the arguments of the shell that sources it
export PATH=/usr/bin:$PATH
# shellcheck disable=SC1091
set +u; source build/setup.bash; set -u   # ROS setup files read unset variables
results="$repo/build/test_results"
mkdir -p "$results"
passed=0; failed=0; failures=(); times=(); last_took=

seconds_since() {   # start (an $EPOCHREALTIME) -> elapsed wall seconds, one decimal
  awk -v a="$1" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }'
}

suite() {   # name, command...
  local name=$1; shift
  local start=$EPOCHREALTIME
  echo "=== $name"
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); failures+=("$name"); fi
  last_took=$(seconds_since "$start")
  echo "=== $name: $last_took s"
}

tier() {   # name, command...: a suite whose time goes into the closing summary
  suite "$@"
  times+=("$1: $last_took s")
}

python_files() {   # every Python file (docs/examples too): *.py, and executables whose shebang names python (nodes/, scripts/)
  find src analysis test scripts nodes bench docs/examples -type f ! -path '*/__pycache__/*' | sort | while read -r f; do
    case "$f" in
      *.py) echo "$f" ;;
      *) head -n 1 "$f" | grep -q '^#!.*python' && echo "$f" ;;
    esac
  done
}

lint() {   # pyflakes (Debian's pyflakes3): unused imports and names, undefined names
  local files
  mapfile -t files < <(python_files)
  pyflakes3 "${files[@]}"
}

rostests() {   # name-filter: every rostest whose name contains it (all for ''), one suite each
  local filter=$1 t name
  for t in test/rostest/*.test; do
    name=$(basename "$t" .test)
    [ -n "$filter" ] && [[ "$name" != *$filter* ]] && continue
    suite "rostest $name" rostest adaptive_autonomy "$name.test"   # --text would exit 0 on failure
  done
}

total_start=$EPOCHREALTIME
if [ -z "$filter" ]; then
  tier lint lint
  tier unit /usr/bin/python3 -m pytest -q -p no:cacheprovider test/unit --junitxml="$results/unit.xml"
fi
if ! $fast; then
  if [ -z "$filter" ]; then
    tier integration /usr/bin/python3 -m pytest -q -p no:cacheprovider test/integration --junitxml="$results/integration.xml"
  fi
  rostests_start=$EPOCHREALTIME
  rostests "$filter"
  took=$(seconds_since "$rostests_start")
  echo "=== rostests: $took s"
  times+=("rostests: $took s")
fi

echo
printf '%s\n' "${times[@]}"
echo "total: $(seconds_since "$total_start") s"
[ ${#failures[@]} -gt 0 ] && echo "failed suites: ${failures[*]}"
echo "suites: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
