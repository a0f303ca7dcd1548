#!/usr/bin/env bash
# CI stage: the Debian package, installed the way a user gets it, renders the golden image.
#   1. scripts/package.sh on the Release build (reused: only packaging work here), lintian without errors;
#   2. dpkg-deb -c (the listing), Depends names libosmesa6 (opened at run time), dpkg -x into a temporary root, which is then moved elsewhere (nothing may depend on
#      where it was unpacked), RIFTLAB_DATA_DIR unset;
#   3. from an unrelated empty folder: the unpacked riftlab must report its data dir inside the unpacked tree (not
#      the checkout), `render --headless --pose yaw=30,pitch=-10,roll=5` at the golden size (320x200) must match
#      tests/render/gl/golden/ypr_30_-10_5.png within the golden tests' thresholds (riftlab_golden_compare), and
#      `demo --headless --frames 5` must write its 5 frames into a fresh riftlab-demo/<date>-<time>/ there;
#   4. the man pages (with their FILES, ENVIRONMENT, EXAMPLES and SEE ALSO sections) and the udev rule are in the
#      package; the rule's name sorts before systemd's 73-seat-late.rules (where TAG+="uaccess" is applied).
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
"$compare" f.png "$RIFTLAB_ROOT/tests/render/gl/golden/ypr_30_-10_5.png" "$tmp/diff.png"

echo "--- riftlab demo --headless --frames 5 (unpacked)"
"$bin" demo --headless --frames 5 --quiet
frames=(riftlab-demo/*/frame_*.png)
[ "${#frames[@]}" -eq 5 ] || { echo "package: demo wrote ${#frames[@]} frames, expected 5: ${frames[*]}"; exit 1; }
echo "demo frames: ${frames[*]}"

for f in usr/share/man/man1/riftlab.1.gz usr/share/man/man1/riftlab-demo.1.gz usr/share/man/man1/riftlab-bench.1.gz \
    usr/share/doc/riftlab/copyright usr/share/doc/riftlab/changelog.gz; do
    [ -f "$root/$f" ] || { echo "package: $f missing"; exit 1; }
done
echo "--- the udev rule"
rules=("$root"/usr/lib/udev/rules.d/*)
[ "${#rules[@]}" -eq 1 ] && [ -f "${rules[0]}" ] || { echo "package: expected one udev rule: ${rules[*]}"; exit 1; }
rule="$(basename "${rules[0]}")"
first="$(printf '%s\n' "$rule" 73-seat-late.rules | LC_ALL=C sort | head -n 1)"
[ "$first" = "$rule" ] && [ "$rule" != 73-seat-late.rules ] ||
    { echo "package: udev rule $rule sorts after 73-seat-late.rules: its TAG+=\"uaccess\" would never apply"; exit 1; }
grep -q 'TAG+="uaccess"' "${rules[0]}" && grep -q 'GROUP="plugdev"' "${rules[0]}" ||
    { echo "package: $rule lacks uaccess or the plugdev fallback"; exit 1; }
echo "udev rule: /usr/lib/udev/rules.d/$rule (sorts before 73-seat-late.rules)"
echo "--- the man pages' sections"
for page in "$root"/usr/share/man/man1/*.1.gz; do
    text="$(zcat "$page")"  # whole first: zcat | grep -q under pipefail fails when grep stops reading early
    for section in FILES ENVIRONMENT EXAMPLES "SEE ALSO"; do
        grep -q "^\.SH \"\{0,1\}$section\"\{0,1\}\$" <<<"$text" ||
            { echo "package: $(basename "$page") has no $section section"; exit 1; }
    done
done
echo "man pages: $(ls "$root"/usr/share/man/man1 | wc -l), each with FILES, ENVIRONMENT, EXAMPLES, SEE ALSO"
echo "package: the unpacked package runs from $root and matches the golden image"
