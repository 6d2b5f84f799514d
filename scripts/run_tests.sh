#!/usr/bin/env bash
# Every test: the linter (pyflakes3), unit tests (no master), integration tests through
# scripts/run_scenario, and every rostest in test/rostest. Exits non-zero if any fails; catkin_make run_tests would not.
# Usage: scripts/run_tests.sh [rostest-name-filter]
set -u
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
export PATH=/usr/bin:$PATH
# shellcheck disable=SC1091
set +u; source build/setup.bash; set -u   # ROS setup files read unset variables
results="$repo/build/test_results"
mkdir -p "$results"
passed=0; failed=0; failures=()

suite() {   # name, command...
  local name=$1; shift
  echo "=== $name"
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); failures+=("$name"); fi
}

python_files() {   # every Python file: *.py, and executables whose shebang names python (nodes/, scripts/)
  find src analysis test scripts nodes bench -type f ! -path '*/__pycache__/*' | sort | while read -r f; do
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

filter=${1:-}
if [ -z "$filter" ]; then
  suite lint lint
  suite unit /usr/bin/python3 -m pytest -q -p no:cacheprovider test/unit --junitxml="$results/unit.xml"
  suite integration /usr/bin/python3 -m pytest -q -p no:cacheprovider test/integration --junitxml="$results/integration.xml"
fi
for t in test/rostest/*.test; do
  name=$(basename "$t" .test)
  [ -n "$filter" ] && [[ "$name" != *$filter* ]] && continue
  suite "rostest $name" rostest adaptive_autonomy "$name.test"   # --text would exit 0 on failure
done

echo
[ ${#failures[@]} -gt 0 ] && echo "failed suites: ${failures[*]}"
echo "suites: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
