#!/usr/bin/env bash
# Every built object has help/NAME-help.pd, and every help patch and every patch in
# patches/ opens headless in the real pd without "couldn't create" or any error.
# -nosound keeps a patch that switches DSP on from reaching for a sound card. No patch
# prints the same console line twice when it opens (36 identical lines tell nobody anything).
set -u
top=${NIW_TOP:-$(cd "$(dirname "$0")/../.." && pwd)}
cd "$top" || exit 1
status=0

objects=(build/pd/niw/*.pd_linux)
if [ ! -e "${objects[0]}" ]; then
  echo "FAIL: no objects in build/pd/niw (make externals)"
  exit 1
fi
for o in "${objects[@]}"; do
  name=$(basename "$o" .pd_linux)
  if [ -f "help/$name-help.pd" ]; then
    echo "ok   [niw/$name] has help/$name-help.pd"
  else
    echo "FAIL [niw/$name] has no help/$name-help.pd"
    status=1
  fi
done

for p in help/*.pd patches/*.pd; do
  [ -f "$p" ] || continue
  out=$(timeout 30 pd -nogui -batch -nosound -noprefs -stderr -path build/pd -path help \
          -path patches -open "$p" -send "pd quit" 2>&1)
  rc=$?
  problems=$(printf '%s\n' "$out" | grep -i -e "couldn't create" -e "error")
  repeated=$(printf '%s\n' "$out" | grep -v '^$' | sort | uniq -d)
  if [ -n "$repeated" ]; then
    echo "FAIL $p prints a line more than once when it opens:"
    printf '%s\n' "$repeated" | sed 's/^/    | /'
    status=1
  fi
  if [ $rc -ne 0 ] || [ -n "$problems" ]; then
    echo "FAIL $p (exit $rc)"
    printf '%s\n' "$out" | sed 's/^/    | /'
    status=1
  else
    echo "ok   $p opens cleanly"
  fi
done
exit $status
