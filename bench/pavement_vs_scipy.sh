#!/usr/bin/env bash
# Localising one step by time reversal, C++ (bench/pavement.cpp, BM_LocaliseStep) against
# the same work in NumPy/SciPy (bench/pavement_scipy.py), in one run on this machine: 8
# channels, 35 footprints (`niw sim pavement`'s library), 4096-sample windows. Prints each
# time in ms per step and the ratios. Builds what it needs (make bench binary and niw).
# usage: bench/pavement_vs_scipy.sh [BUILD_DIR]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
make -C "$top" --no-print-directory BUILD="$build" "$build/bench/pavement" "$build/bin/niw" >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/bin/niw" sim pavement --library "$work/lib" 2>/dev/null
# One core: pin both to the same CPU when taskset is there.
pin=()
command -v taskset >/dev/null && pin=(taskset -c 0)
cpp_us=$("${pin[@]}" "$build/bench/pavement" --benchmark_filter=BM_LocaliseStep --benchmark_min_time=1 \
  --benchmark_format=csv 2>/dev/null | awk -F, '/BM_LocaliseStep/ {print $3; exit}')
cpp_ms=$(awk -v u="$cpp_us" 'BEGIN {printf "%.3f", u / 1000}')
py=$("${pin[@]}" /usr/bin/python3 "$top/bench/pavement_scipy.py" "$work/lib" --repeat 100)
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; one core used"
printf '%-18s %9s ms per step\n' "C++ (FFTW)" "$cpp_ms"
echo "$py" | while read -r name ms rest; do
  printf '%-18s %9s ms per step   %s x the C++ time\n' "$name" "$ms" "$(awk -v a="$ms" -v b="$cpp_ms" 'BEGIN {printf "%.1f", a / b}')"
done
