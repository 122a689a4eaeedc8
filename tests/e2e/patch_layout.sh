#!/usr/bin/env bash
# Every help and application patch laid out so that Pd 0.53 draws nothing over anything
# else: no overlapping boxes, comments, GUI objects or labels, no wire through a box, every
# window (subpatches and abstractions too) at most 1280 x 800 and holding all its boxes.
# The geometry is patches/gen/pdbox.py's (wires: pdwires.py); tests/e2e/gui_patches.sh checks
# it against the boxes and wires the real GUI draws.
set -u
top=${NIW_TOP:-$(cd "$(dirname "$0")/../.." && pwd)}
cd "$top" || exit 1
exec /usr/bin/python3 tests/e2e/patch_layout.py help/*.pd patches/*.pd
