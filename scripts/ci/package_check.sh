#!/usr/bin/env bash
# CI stage: the Debian package, installed the way a user gets it, renders the golden image.
#   1. scripts/package.sh on the Release build (reused: only packaging work here), lintian without errors;
#   2. dpkg-deb -c (the listing), Depends names libosmesa6 (opened at run time), dpkg -x into a temporary root, which is then moved elsewhere (nothing may depend on
#      where it was unpacked), RIFTLAB_DATA_DIR unset;
#   3. from an unrelated empty folder: the unpacked riftlab must report its data dir inside the unpacked tree (not
#      the checkout), `render --headless --pose yaw=30,pitch=-10,roll=5` at the golden size (320x200) must match
#      tests/render_gl/golden/ypr_30_-10_5.png within the golden tests' thresholds (riftlab_golden_compare), and
#      `demo --headless --frames 5` must write its 5 frames into a fresh riftlab-demo/<date>-<time>/ there;
#   4. the man pages and the udev rule are in the package.
# Usage: bash scripts/ci/package_check.sh [BUILD_DIR]     (default: build; needs riftlab_golden_compare built there)
set -euo pipefail
source "$(dirname "$0")/common.sh"
stage_begin package
build="${1:-build}"
compare="$RIFTLAB_ROOT/$build/bin/riftlab_golden_compare"
[ -x "$compare" ] || cmake --build "$build" -j"$RIFTLAB_JOBS" --target riftlab_golden_compare

deb="$(bash scripts/package.sh "$build" | tee /dev/stderr | tail -1)"
echo "--- dpkg-deb -c $deb"
dpkg-deb -c "$deb"
depends="$(dpkg-deb -f "$deb" Depends)"
echo "Depends: $depends"
# libOSMesa is opened at run time, so the package must name it (dpkg-shlibdeps cannot see it).
grep -q "libosmesa6" <<<"$depends" || { echo "package: Depends lacks libosmesa6"; exit 1; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"; stage_end_trap $?' EXIT
dpkg -x "$deb" "$tmp/unpacked"
mv "$tmp/unpacked" "$tmp/moved"
root="$tmp/moved"
unset RIFTLAB_DATA_DIR
mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"
bin="$root/usr/bin/riftlab"

echo "--- riftlab --version"
"$bin" --version | tee version.txt
grep -qx "data: $root/usr/share/riftlab (next to the executable)" version.txt ||
    { echo "package: the unpacked riftlab does not use its own share/riftlab"; exit 1; }
if grep -aqF "$RIFTLAB_ROOT/shaders" "$bin"; then
    echo "package: the binary names the checkout's shaders folder ($RIFTLAB_ROOT/shaders)"
    exit 1
fi

echo "--- riftlab render (unpacked) vs the golden image"
"$bin" render --headless --pose yaw=30,pitch=-10,roll=5 --width 320 --height 200 --out f.png
"$compare" f.png "$RIFTLAB_ROOT/tests/render_gl/golden/ypr_30_-10_5.png" "$tmp/diff.png"

echo "--- riftlab demo --headless --frames 5 (unpacked)"
"$bin" demo --headless --frames 5 --quiet
frames=(riftlab-demo/*/frame_*.png)
[ "${#frames[@]}" -eq 5 ] || { echo "package: demo wrote ${#frames[@]} frames, expected 5: ${frames[*]}"; exit 1; }
echo "demo frames: ${frames[*]}"

for f in usr/share/man/man1/riftlab.1.gz usr/share/man/man1/riftlab-demo.1.gz usr/share/man/man1/riftlab-bench.1.gz \
    usr/lib/udev/rules.d/90-riftlab-dk1.rules usr/share/doc/riftlab/copyright usr/share/doc/riftlab/changelog.gz; do
    [ -f "$root/$f" ] || { echo "package: $f missing"; exit 1; }
done
echo "package: the unpacked package runs from $root and matches the golden image"
