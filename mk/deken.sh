#!/usr/bin/env bash
# Makes the deken package: build/niw[vVERSION](Linux-amd64-32).dek, a zip of one folder
# niw/ that a Pd user unzips into a folder on Pd's search path (or lets Help > Find
# externals install). It holds the objects (stripped), their help patches, the
# application patches with their abstractions and the small example data they use, and
# every shared library the objects need beyond the base system (libsndfile with its
# codecs, FFTW), in niw/lib/ with their copyright files: the objects find them through
# their $ORIGIN/lib run path (externals/Makefile), so the package works on a Pd machine
# without those libraries.
#   mk/deken.sh BUILD_DIR VERSION
set -eu
build=$1 version=$2
stage=$build/deken
pkg=$stage/niw
rm -rf "$stage"
mkdir -p "$pkg/lib/copyright"

# The objects, help patches (and the data they play: trloc-example/), niw-meta.pd, README
# and LICENSE as pd-lib-builder installs them for build/pd, the binaries stripped of
# their debugging sections.
cp -a "$build"/pd/niw/. "$pkg"/
for obj in "$pkg"/*.pd_linux; do strip --strip-unneeded "$obj"; done
[ -f "$pkg/trloc-example/footprints.csv" ] && [ -f "$pkg/trloc-example/walk.wav" ] ||
  { echo "deken: $build/pd/niw has no trloc-example/ (make externals installs it)" >&2; exit 1; }

# The application patches, their abstractions and data (the generators stay behind).
mkdir -p "$pkg/patches"
cp -a patches/*.pd "$pkg/patches/"
for d in patches/*/; do
  case $(basename "$d") in gen) continue ;; esac
  cp -a "$d" "$pkg/patches/"
done

# Libraries outside the base system (the C and C++ runtimes every Debian and Ubuntu
# has, since apt itself needs them), found by ldd from the objects as built.
base='^(linux-vdso|ld-linux|libc|libm|libdl|libpthread|librt|libstdc\+\+|libgcc_s)\.so'
declare -A wanted=()
for obj in "$pkg"/*.pd_linux; do
  while read -r name _ path _; do
    [[ $name =~ $base ]] && continue
    [ -n "${path:-}" ] && [ -f "$path" ] || { echo "deken: $obj needs $name, which is not found" >&2; exit 1; }
    wanted[$name]=$path
  done < <(ldd "$obj" | awk '$2 == "=>" { print $1, $2, $3 }')
done
for name in "${!wanted[@]}"; do
  path=${wanted[$name]}
  cp -L "$path" "$pkg/lib/$name"
  chmod 644 "$pkg/lib/$name"
  strip --strip-unneeded "$pkg/lib/$name"
  # and finds its own dependencies beside it, however it is loaded
  patchelf --set-rpath '$ORIGIN' "$pkg/lib/$name"
  # each library's Debian copyright file travels with it
  deb=$(dpkg -S "$(readlink -f "$path")" 2>/dev/null | head -n 1 | cut -d: -f1 || true)
  [ -z "$deb" ] && deb=$(dpkg -S "$path" 2>/dev/null | head -n 1 | cut -d: -f1 || true)
  if [ -n "$deb" ] && [ -f "/usr/share/doc/$deb/copyright" ]; then
    cp "/usr/share/doc/$deb/copyright" "$pkg/lib/copyright/$deb"
    printf '%s %s\n' "$deb" "$(dpkg-query -W -f='${Version}' "$deb")" >>"$stage/versions"
  fi
done
cat >"$pkg/lib/README.txt" <<'EOF'
Shared libraries the niw objects use, copied from Debian 12 (bookworm) so that the
objects work on a machine without them; each package's copyright file is in copyright/.
The objects look here first (run path $ORIGIN/lib), then in the system's folders.
Their source is that of these Debian packages, at these versions:
EOF
sort "$stage/versions" | sed 's/^/  /' >>"$pkg/lib/README.txt"

dek="niw[v$version](Linux-amd64-32).dek"
rm -f "$build/$dek"
(cd "$stage" && zip -qr "../$dek" niw)
(cd "$build" && sha256sum "$dek" >"$dek.sha256")
echo "deken package: $build/$dek ($(du -sh "$build/$dek" | cut -f1); ${#wanted[@]} bundled libraries)"
