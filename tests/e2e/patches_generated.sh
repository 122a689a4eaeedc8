#!/usr/bin/env bash
# Every generated application patch is what its generator in patches/gen writes: each
# generator runs on a copy of patches/ and its output must equal the committed patch byte
# for byte (edit the generator, run it, commit both).
set -u
top=${NIW_TOP:-$(cd "$(dirname "$0")/../.." && pwd)}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$top/patches" "$work/patches"
status=0 n=0
for g in "$top"/patches/gen/*.py; do
  # the generators are the scripts that write a patch; pdpatch, pdbox, pdtidy are modules
  grep -q '^with open(.*"w") as f:' "$g" || continue
  name=$(basename "$g")
  if ! (cd "$work" && /usr/bin/python3 "patches/gen/$name" >"$work/$name.log" 2>&1); then
    echo "FAIL $name does not run:"; sed 's/^/    | /' "$work/$name.log"; status=1; continue
  fi
  n=$((n + 1))
done
for p in "$top"/patches/*.pd; do
  if cmp -s "$p" "$work/patches/$(basename "$p")"; then
    echo "ok   patches/$(basename "$p") is as generated (or hand-made)"
  else
    echo "FAIL patches/$(basename "$p") differs from what its generator writes:"
    diff "$p" "$work/patches/$(basename "$p")" | head -n 10 | sed 's/^/    | /'
    status=1
  fi
done
echo "$n generators run"
[ "$n" -ge 6 ] || { echo "FAIL only $n generators found"; status=1; }
exit $status
