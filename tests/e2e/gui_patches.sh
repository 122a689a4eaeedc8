#!/usr/bin/env bash
# Every help and application patch opened in the real Pd GUI (pd with its Tcl GUI under
# Xvfb), as a person would see it: one pd opens them in turn (tests/e2e/lib/gui/
# niwshots-plugin.tcl), saves a screenshot of each window (and of each help patch's
# [pd reference]) under build/gui/, and the test
# fails on any error in Pd's console (Tcl errors, objects that do not create) and when the
# boxes the GUI drew differ from the layout test's (tests/e2e/gui_compare.py). Skips with
# one line where no X server can be started.
set -u
top=${NIW_TOP:-$(cd "$(dirname "$0")/../.." && pwd)}
cd "$top" || exit 1
out=$top/build/gui
work=$(mktemp -d)
xpid=
trap '[ -n "$xpid" ] && kill $xpid 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT

if ! command -v Xvfb >/dev/null; then
  echo "SKIP: no Xvfb here to start an X server for the Pd GUI (Debian: apt install xvfb)"
  exit 0
fi
if [ ! -f /usr/lib/puredata/tcl/pd-gui.tcl ] || ! command -v import >/dev/null; then
  echo "FAIL: the Pd GUI or ImageMagick is missing (mk/deps.sh installs puredata-gui and imagemagick)"
  exit 1
fi
# a free display number from Xvfb itself; 1600 x 1000 leaves room around a 1280 x 800 window
Xvfb -displayfd 3 -screen 0 1600x1000x24 -nolisten tcp 3>"$work/display" 2>"$work/xvfb.log" &
xpid=$!
for _ in $(seq 50); do [ -s "$work/display" ] && break; kill -0 $xpid 2>/dev/null || break; sleep 0.1; done
if [ ! -s "$work/display" ]; then
  echo "SKIP: no X server could be started (Xvfb: $(head -c 200 "$work/xvfb.log" | tr '\n' ' '))"
  exit 0
fi
export DISPLAY=:$(head -n 1 "$work/display")

rm -rf "$out"
mkdir -p "$out"
# NIW_GUI_PATCHES="a.pd b.pd": only those (while working on them)
patches=(${NIW_GUI_PATCHES:-help/*.pd patches/*.pd})
# a patch with a [pd demo] (its toggle receives NAME-demo) plays it before its screenshot
for p in "${patches[@]}"; do
  demo=$(basename "$p" .pd)-demo
  grep -q " $demo " "$p" || demo=-
  # with NIW_GUI_SUBPATCHES=1 its top level's subpatches too (for a look, as NAME--SUB.png)
  subs=
  if [ "${NIW_GUI_SUBPATCHES:-0}" = 1 ]; then
    subs=$(grep -o '^#X restore [0-9-]* [0-9-]* pd [A-Za-z0-9_-]*;' "$p" | sed 's/.* pd //; s/;$//' | grep -vx reference | sort -u | paste -sd, -)
  fi
  echo "$top/$(dirname "$p") $(basename "$p") $demo $subs"
done > "$work/list"
NIW_GUI_LIST=$work/list NIW_GUI_OUT=$out timeout 120 pd -noprefs -nosound \
  -path "$top/tests/e2e/lib/gui" -path "$top/build/pd" -path "$top/help" -path "$top/patches" \
  > "$out/pd.log" 2>&1
rc=$?
status=0
if [ $rc -ne 0 ] || [ ! -f "$out/console.txt" ]; then
  echo "FAIL: pd with its GUI exited $rc before it had opened every patch"
  sed 's/^/    | /' "$out/pd.log" | tail -n 20
  exit 1
fi
shots=$(ls "$out"/*.png 2>/dev/null | wc -l)
echo "$shots screenshots of ${#patches[@]} patches in $out"
for p in "${patches[@]}"; do
  if [ -s "$out/$(basename "$p" .pd).png" ]; then echo "ok   $p: screenshot"; else echo "FAIL $p: no screenshot"; status=1; fi
done
if [ -s "$out/console.txt" ]; then
  echo "FAIL: errors in Pd's console:"
  sed 's/^/    | /' "$out/console.txt"
  status=1
else
  echo "ok   no error and no Tcl error in Pd's console"
fi
/usr/bin/python3 tests/e2e/gui_compare.py "$out" "${patches[@]}" || status=1
exit $status
