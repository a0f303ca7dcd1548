#!/bin/sh
# Issue 28 item 4: every generated man page (help2man, cmake/riftlab_manpages.cmake) has FILES, ENVIRONMENT,
# EXAMPLES, SEE ALSO and DEVICE ACCESS sections, names RIFTLAB_DATA_DIR, the installed udev rule and udevadm, and
# riftlab-demo.1 lists the demo's keys (from `riftlab demo --help`, i.e. app/common/keys.hpp's table).
# Usage: check_man_pages.sh MAN_DIR UDEV_RULE
set -u
dir="$1"
rule="$2"
n=0
for p in "$dir"/*.1.gz; do
    n=$((n + 1))
    t="$(zcat "$p")" || exit 1
    for s in FILES ENVIRONMENT EXAMPLES '"SEE ALSO"' '"DEVICE ACCESS"'; do
        printf '%s\n' "$t" | grep -qx ".SH $s" || { echo "$p: no .SH $s"; exit 1; }
    done
    for w in RIFTLAB_DATA_DIR XDG_CONFIG_HOME "$rule" udevadm riftlab-demo; do
        printf '%s\n' "$t" | sed 's/\\-/-/g' | grep -qF "$w" || { echo "$p: does not name $w"; exit 1; }
    done
done
echo "$n man pages, each with FILES, ENVIRONMENT, EXAMPLES, SEE ALSO and DEVICE ACCESS"
[ "$n" -ge 13 ] || { echo "expected at least 13 pages"; exit 1; }
d="$(zcat "$dir/riftlab-demo.1.gz")"
for k in F1 H R space Esc; do
    printf '%s\n' "$d" | grep -qx "$k" || { echo "riftlab-demo.1: key $k not listed"; exit 1; }
done
echo "riftlab-demo.1 lists the keys F1 H R space Esc"
