#!/usr/bin/env bash
# The deken package as a Pd user gets it: unzipped into a fresh HOME the two ways README
# gives (deken's folder ~/Documents/Pd/externals added under Preferences > Path, or Pd's
# default user folder ~/.local/lib/pd/extra with no settings at all); every help and
# application patch opened from the installed folder, headless, without an error; and
# ldd: every library the objects and the bundled libraries need resolves either inside
# the package or to the base system's C and C++ runtimes.
set -u
cd "$NIW_TOP"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=()
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fails+=("$1"); fi; }

make --no-print-directory deken >"$tmp/deken.log" 2>&1 || { cat "$tmp/deken.log"; exit 1; }
dek=$(ls build/niw\[v*\]\(Linux-amd64-32\).dek)
size=$(stat -c %s "$dek")
check "the package's checksum file matches" '(cd build && sha256sum -c --status "$(basename "$dek").sha256")'

check "package under 8 MB ($size bytes)" '[ "$size" -lt 8000000 ]'

# 1. deken's folder, on the search path as Preferences > Path (or deken) writes it.
home=$tmp/home
ext=$home/Documents/Pd/externals
mkdir -p "$ext"
unzip -q "$dek" -d "$ext"
printf 'standardpath: 1\nnpath: 1\npath1: %s\n' "$ext" >"$home/.pdsettings"
pkg=$ext/niw

# No binary keeps its debugging sections.
unstripped=$(for f in "$pkg"/*.pd_linux "$pkg"/lib/*.so*; do
  readelf -S "$f" 2>/dev/null | grep -q '\.debug_info' && basename "$f"; done)
check "binaries stripped${unstripped:+ (not: $unstripped)}" '[ -z "$unstripped" ]'

# ldd: nothing unresolved, nothing outside the package but the base runtimes.
base='^(linux-vdso|ld-linux-x86-64|libc|libm|libdl|libpthread|librt|libstdc\+\+|libgcc_s)\.so'
outside=()
for f in "$pkg"/*.pd_linux "$pkg"/lib/*.so*; do
  while read -r name arrow path _; do
    [ "$arrow" = "=>" ] || continue
    [[ $name =~ $base ]] && continue
    case $path in "$pkg"/lib/*) ;; *) outside+=("$(basename "$f"): $name => $path") ;; esac
  done < <(env -u LD_LIBRARY_PATH ldd "$f")
done
check "every library resolves inside the package or to the base system${outside:+ (${outside[*]})}" \
  '[ ${#outside[@]} -eq 0 ]'
nf=$(for f in "$pkg"/*.pd_linux; do ldd "$f"; done | grep -c 'not found')
check "no library unresolved" '[ "$nf" -eq 0 ]'
nobj=$(ls "$pkg"/*.pd_linux | wc -l)
nhelp=$(ls "$pkg"/*-help.pd | wc -l)
check "a help patch beside each of the $nobj objects" '[ "$nobj" -gt 0 ] && [ "$nhelp" -ge "$nobj" ]'
napp=$(ls "$pkg"/patches/*.pd 2>/dev/null | wc -l)
check "the application patches are in the package ($napp)" '[ "$napp" -ge 5 ]'

# Every help and application patch, opened from the installed folder with the user's
# settings (no -path of ours, no -noprefs), creates everything without an error.
opened=0 bad=()
for p in "$pkg"/*-help.pd "$pkg"/patches/*.pd; do
  out=$(cd "$tmp" && HOME=$home timeout 20 pd -nogui -batch -stderr -open "$p" -send "pd quit" 2>&1)
  if printf '%s' "$out" | grep -qiE "couldn't create|error|can't open|not found"; then
    bad+=("$(basename "$p"): $(printf '%s' "$out" | grep -iE "couldn't create|error|can't open|not found" | head -n 1)")
  fi
  opened=$((opened + 1))
done
check "$opened patches open from ~/Documents/Pd/externals/niw without an error${bad:+ (${bad[*]})}" \
  '[ ${#bad[@]} -eq 0 ] && [ "$opened" -gt 0 ]'

# The trloc~ example works with nothing but the package: trloc~-help.pd, opened from the
# installed folder in real time (-nosound, at Pd's default 44.1 kHz: the 8 kHz library
# resampled at a ratio that is not whole), loads trloc-example/ and, sent `play`, plays
# the walk into [niw/trloc~]; its steps (printed by the help patch) are scored against
# the walk's truth. The bounds are what niw locate gives on the same files (every step
# within one line, 71% of the steps inside on the right tile), less one step.
printf '%s\n' '#N canvas 0 0 400 200 12;' '#X obj 10 10 r trloc-example-done;' '#X obj 10 40 delay 300;' \
  '#X msg 10 70 \; pd quit;' '#X obj 200 10 loadbang;' '#X obj 200 40 delay 60000;' '#X msg 200 70 \; pd quit 1;' \
  '#X connect 0 0 1 0;' '#X connect 1 0 2 0;' '#X connect 3 0 4 0;' '#X connect 4 0 5 0;' >"$tmp/quit-after-walk.pd"
out=$(cd "$tmp" && HOME=$home timeout 90 pd -nogui -nosound -stderr -open "$pkg/trloc~-help.pd" \
  -open "$tmp/quit-after-walk.pd" -send "pd dsp 1" -send "trloc-example play" 2>&1)
check "trloc~-help resamples the example library to Pd's rate as it loads" \
  'printf "%s" "$out" | grep -q "trloc-example: 35 corners .* at 44100 Hz (resampled from 8000 Hz); calibrated"'
score=$(printf '%s\n' "$out" | awk -v truth="$pkg/trloc-example/walk-truth.csv" '
  BEGIN { n = 0
          while ((getline l < truth) > 0) { if (l ~ /^t,/) continue; split(l, f, ",")
            n++; tin[n] = f[4]; trow[n] = f[5]; tcol[n] = f[6]; tline[n] = f[7]; tlev[n] = f[8] } }
  /^trloc~: step / { s++; row[s] = $5; col[s] = $6; line[s] = $7 }
  /^trloc~: alarm / { a++; lev[a] = $3 }
  END { for (k = 1; k <= n; k++) {
          d = line[k] - tline[k]; if (d < 0) d = -d
          near += (k <= s && d <= 1); exact += (k <= s && d == 0); levok += (k <= a && lev[k] == tlev[k])
          if (tin[k]) { inside++; tile += (k <= s && row[k] == trow[k] && col[k] == tcol[k]) }
          else { outside++; edge += (k <= s && line[k] == tline[k]) } }
        printf "%d %d %d %d %d %d %d %d %d %d\n", n, s, a, near, exact, levok, inside, tile, outside, edge }')
read -r n_true n_steps n_alarms near exact levok inside tile outside edge <<<"$score"
check "trloc~-help locates the bundled walk: $n_steps steps and $n_alarms alarms for $n_true true ones" \
  '[ "$n_true" -eq 10 ] && [ "$n_steps" -eq "$n_true" ] && [ "$n_alarms" -eq "$n_true" ]'
check "... every step within one line of the truth ($near of $n_true), $exact on the right line (at least 7)" \
  '[ "$near" -eq "$n_true" ] && [ "$exact" -ge 7 ]'
check "... $tile of the $inside steps inside on the right tile (at least 5), $edge of the $outside outside on the nearest edge line" \
  '[ "$tile" -ge 5 ] && [ "$edge" -eq "$outside" ]'
check "... the warning level right for $levok of $n_true steps (at least 8)" '[ "$levok" -ge 8 ]'

# 2. Pd's default user folder: no settings, nothing on the path but Pd's standard one.
home2=$tmp/home2
mkdir -p "$home2/.local/lib/pd/extra"
unzip -q "$dek" -d "$home2/.local/lib/pd/extra"
{
  printf '#N canvas 0 0 400 300 10;\n'
  k=0
  for obj in "$home2"/.local/lib/pd/extra/niw/*.pd_linux; do
    printf '#X obj 10 %d niw/%s;\n' $((10 + 20 * k)) "$(basename "$obj" .pd_linux)"
    k=$((k + 1))
  done
} >"$tmp/all.pd"
out=$(cd "$tmp" && HOME=$home2 timeout 20 pd -nogui -batch -stderr -open "$tmp/all.pd" -send "pd quit" 2>&1)
check "every object creates from ~/.local/lib/pd/extra with Pd's defaults" \
  '! printf "%s" "$out" | grep -qiE "couldn.t create|error"'

# 3. A Pd machine without those libraries: in a private mount namespace the system's
# copy of every bundled library is hidden (an empty file bound over it), so only the
# package's own can load. Needs root (unshare); skipped with a line otherwise.
if [ "$(id -u)" -eq 0 ] && unshare -m true 2>/dev/null; then
  hide=""
  for lib in "$pkg"/lib/*.so*; do
    sys=$(ldconfig -p | awk -v n="$(basename "$lib")" '$1 == n { print $NF; exit }')
    [ -n "$sys" ] && hide+="mount --bind /dev/null $(readlink -f "$sys"); "
  done
  out=$(cd "$tmp" && HOME=$home2 unshare -m sh -c "$hide timeout 20 pd -nogui -batch -stderr -open $tmp/all.pd -send 'pd quit'" 2>&1)
  check "every object creates with the system's libsndfile, FFTW and codecs hidden" \
    '! printf "%s" "$out" | grep -qiE "couldn.t create|error|cannot open"'
else
  echo "skip the system libraries hidden (needs root and unshare)"
fi

if [ ${#fails[@]} -gt 0 ]; then
  printf 'failed: %s\n' "${fails[@]}"
  exit 1
fi
echo "deken package installed and used from a fresh HOME: $nobj objects, $opened patches"
