# Sourced by the e2e scripts: where things are, a scratch folder ($work; each script sets
# its own trap to remove it), and `check NAME COMMAND...`, which counts failures in $fails.
top=${NIW_TOP:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)}
niw=${NIW:-$top/build/bin/niw}
lib=$top/tests/e2e/lib
export PYTHONPATH="$lib${PYTHONPATH:+:$PYTHONPATH}"  # checks.py, pdrun.py, osc.py for the Python parts
work=$(mktemp -d)
export XDG_CACHE_HOME=$work/cache  # niw locate's calibration cache: each test its own, never the user's
fails=0 failed_checks=""
check() {  # check NAME CONDITION...
  local name=$1; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fails=$((fails + 1)); failed_checks+="FAIL $name"$'\n'; fi
}
# wait_for FILE PATTERN N SECONDS: FILE has N lines matching PATTERN within SECONDS.
wait_for_lines() {
  local k
  for k in $(seq $(($4 * 10))); do
    [ "$(grep -c -- "$2" "$1")" -ge "$3" ] && return 0
    sleep 0.1
  done
  return 1
}
