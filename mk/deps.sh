#!/usr/bin/env bash
# Installs the Debian packages niw needs that are missing (Debian 12). Runs apt-get
# only when something is missing; as root directly, otherwise through sudo.
set -eu
pkgs=(
  build-essential pkg-config clang libclang-rt-14-dev
  libgtest-dev libbenchmark-dev
  puredata-core puredata-dev pd-lib-builder pd-comport
  libsimavr-dev simavr gcc-avr avr-libc binutils-avr libelf-dev
  libfftw3-dev libeigen3-dev libsndfile1-dev
  liblo-tools socat zip patchelf gnuplot-nox iproute2
  python3-numpy python3-scipy
  jackd2 jack-tools
  guitarix-common libzita-convolver-dev
  puredata-gui xvfb x11-apps xdotool imagemagick
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "niw: installing missing Debian packages: ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq || true
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
