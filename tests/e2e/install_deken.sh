#!/usr/bin/env bash
# `make install` honours DESTDIR and the Pd externals path and installs the niw/ folder
# (objects, help patches, niw-meta.pd) and the niw command with its firmware.
set -eu
cd "$NIW_TOP"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
make --no-print-directory install DESTDIR="$tmp/root" PDLIBDIR=/opt/pd-ext PREFIX=/opt/niw >"$tmp/install.log" 2>&1 \
  || { cat "$tmp/install.log"; exit 1; }
dir=$tmp/root/opt/pd-ext/niw
[ -f "$dir/niw-meta.pd" ] || { echo "no niw-meta.pd in $dir"; exit 1; }
[ -x "$tmp/root/opt/niw/bin/niw" ] || { echo "niw command not installed"; exit 1; }
n=0
for help in help/*-help.pd; do
  [ -f "$dir/$(basename "$help")" ] || { echo "help patch $help not installed"; exit 1; }
done
for obj in build/pd/niw/*.pd_linux; do
  name=$(basename "$obj")
  [ -f "$dir/$name" ] || { echo "object $name not installed"; exit 1; }
  n=$((n + 1))
done
[ "$n" -gt 0 ] || { echo "no objects built"; exit 1; }
# Every installed object loads from the installed folder alone, as [niw/NAME].
for obj in "$dir"/*.pd_linux; do
  name=$(basename "$obj" .pd_linux)
  printf '#N canvas 0 0 300 200 10;\n#X obj 10 10 niw/%s;\n' "$name" >"$tmp/load.pd"
  out=$(timeout 10 pd -nogui -batch -noprefs -stderr -path "$tmp/root/opt/pd-ext" -open "$tmp/load.pd" -send "pd quit" 2>&1)
  if printf '%s' "$out" | grep -qiE "couldn't create|error"; then echo "installed [niw/$name] fails: $out"; exit 1; fi
done
# The installed command finds its firmware.
"$tmp/root/opt/niw/bin/niw" sim shoe --baud 115200 --seconds 0.01 -o "$tmp/bytes.bin" 2>"$tmp/sim.log" \
  || { echo "installed niw sim shoe failed: $(cat "$tmp/sim.log")"; exit 1; }
[ -s "$tmp/bytes.bin" ] || { echo "installed niw sim shoe sent nothing"; exit 1; }

echo "install ok: $n objects (the deken package: deken_fresh_home.sh)"
