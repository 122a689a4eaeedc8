# Sourced by the e2e scripts: where things are, a scratch folder ($work; each script sets
# its own trap to remove it), and `check NAME COMMAND...`, which counts failures in $fails.
top=${NIW_TOP:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)}
niw=${NIW:-$top/build/bin/niw}
lib=$top/tests/e2e/lib
work=$(mktemp -d)
fails=0
check() {  # check NAME CONDITION...
  local name=$1; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fails=$((fails + 1)); fi
}
