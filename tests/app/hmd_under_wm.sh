#!/bin/sh
# The two-window demo on a desktop (issue 28): Xorg with the dummy driver and two monitors (scripts/x-two-monitors.sh:
# DUMMY0 1920x1080 at 0,0, the desktop; DUMMY1 1280x800 at 1920,0, the Rift's panel) and openbox as window manager.
#
#   hmd_under_wm.sh demo   RIFTLAB X_TWO_MONITORS OUTDIR
#       `riftlab demo --source emulator`: root-window screenshots (imagemagick `import -window root`) must show the
#       stereo view in the Rift's monitor region 10 s after start, after the desktop window was activated
#       (`xdotool windowactivate`), after a key press (F1, to the desktop window) and after the desktop window was
#       minimised; then DUMMY1 is switched off and on again (xrandr): the demo follows it to one window and back to
#       two without a restart, and the view is on DUMMY1 again. Esc quits; exit 0 and the summary lines.
#   hmd_under_wm.sh replay RIFTLAB X_TWO_MONITORS OUTDIR
#       `riftlab demo --replay` of a 3 s log through --script: from its start at the first frame, pause at 1.5 s, a
#       backward seek, play, a forward seek, play to the end of the log, "play from start" (Play at the end) and quit:
#       the UI's redraw count rises between every two steps and the end-of-log banner is drawn.
#
# Exit 0 passed, 1 failed, 77 skipped (a program missing, or not root: Xorg needs it here), 2 bad usage.
set -u
[ $# -eq 4 ] || { echo "usage: $0 demo|replay RIFTLAB X_TWO_MONITORS OUTDIR" >&2; exit 2; }
mode=$1 bin=$2 x2=$3 out=$4
case $mode in demo | replay) ;; *) echo "$0: no mode '$mode' (demo or replay)" >&2; exit 2 ;; esac

skip() { echo "SKIP: $* (scripts/setup.sh installs xserver-xorg-video-dummy, openbox, xdotool, imagemagick," \
    "x11-utils, x11-xserver-utils)"; exit 77; }
for p in Xorg xrandr openbox xdotool xprop import convert; do
    command -v "$p" >/dev/null 2>&1 || skip "$p not found"
done
[ -e /usr/lib/xorg/modules/drivers/dummy_drv.so ] || skip "the Xorg dummy driver is not installed"
[ "$(id -u)" -eq 0 ] || skip "Xorg with the dummy driver needs root here"
[ -x "$bin" ] || { echo "$0: $bin is not an executable" >&2; exit 2; }
bin=$(realpath "$bin") x2=$(realpath "$x2") out=$(realpath -m "$out")

rm -rf "$out" && mkdir -p "$out/config" "$out/cache" || exit 1
cd "$out" || exit 1
fail=0
bad() { echo "FAIL: $*"; fail=1; }

# The stereo view in the Rift's monitor region of a root screenshot: both eyes' lower middle (the floor grid, maybe
# cubes) with contrast and brighter than black, as the two-window test checks hmd.png (luma mean > 30, sd > 15).
view_on_rift() {  # SHOT WHAT
    [ -s "$1" ] || { bad "$2: no screenshot $1"; return; }
    for eye in "236x340+2320+420 left" "156x340+2564+420 right"; do
        set -- "$1" "$2" $eye
        stats=$(convert "$1" -crop "$3" +repage -colorspace Gray -format '%[fx:255*mean] %[fx:255*standard_deviation]' info:)
        echo "$2: $4 eye on DUMMY1: luma mean, sd = $stats"
        echo "$stats" | awk '{ exit !($1 > 30 && $2 > 15) }' || bad "$2: no stereo view in the $4 eye on DUMMY1 ($stats)"
    done
}

cat > inner.sh <<EOF
export XDG_CONFIG_HOME='$out/config' XDG_CACHE_HOME='$out/cache' HOME='$out'
openbox --sm-disable > openbox.log 2>&1 &
for i in \$(seq 1 100); do xprop -root _NET_SUPPORTING_WM_CHECK 2>/dev/null | grep -q 'window id' && break; sleep 0.1; done
xprop -root _NET_SUPPORTING_WM_CHECK | grep -q 'window id' || { echo 'openbox did not start'; cat openbox.log; exit 1; }
EOF

if [ "$mode" = demo ]; then
    cat >> inner.sh <<EOF
'$bin' demo --source emulator --frames 0 --out '$out/demo' > demo.log 2>&1 & pid=\$!
for i in \$(seq 1 600); do grep -q 'first frame shown' demo.log && break; kill -0 \$pid 2>/dev/null || break; sleep 0.1; done
sleep 10; import -window root start.png
desk=\$(xdotool search --name 'riftlab demo .tuning.' | head -n 1)
[ -n "\$desk" ] || echo 'no desktop window found'
xdotool windowactivate --sync \$desk; sleep 2; import -window root activated.png
xdotool key F1; sleep 2; import -window root key.png
xdotool windowminimize --sync \$desk; sleep 2; import -window root minimised.png
xrandr --output DUMMY1 --off; sleep 3
xrandr --output DUMMY1 --mode 1280x800_60 --right-of DUMMY0; sleep 5; import -window root replugged.png
desk=\$(xdotool search --name 'riftlab demo .tuning.' | tail -n 1)
xdotool windowactivate --sync \$desk; sleep 0.5; xdotool key Escape
for i in \$(seq 1 100); do kill -0 \$pid 2>/dev/null || break; sleep 0.1; done
if kill -0 \$pid 2>/dev/null; then echo 'still running 10 s after Esc'; kill \$pid; fi
wait \$pid; rc=\$?; cat demo.log; exit \$rc
EOF
else
    cat >> inner.sh <<EOF
'$bin' sim --scenario look_around --seconds 3 --seed 1 --out log.csv > sim.log 2>&1 || { cat sim.log; exit 1; }
timeout 90 '$bin' demo --replay log.csv --frames 0 --out '$out/demo' \
    --script '0:seek=0,1.5:pause,2.5:seek=0.5,3.5:play,4.5:seek=2,7:report,8:play,9:report,10:quit' > demo.log 2>&1
rc=\$?; cat demo.log; exit \$rc
EOF
fi

"$x2" -- sh inner.sh > run.log 2>&1
rc=$?
cat run.log
[ $rc -eq 0 ] || bad "the run exited $rc"

if [ "$mode" = demo ]; then
    grep -q 'output: HMD window full screen on DUMMY1' run.log || bad "no two windows at start"
    view_on_rift start.png "10 s after start"
    view_on_rift activated.png "desktop window activated"
    view_on_rift key.png "after a key press"
    view_on_rift minimised.png "desktop window minimised"
    grep -q "monitors: the Rift's monitor DUMMY1 went away" run.log || bad "DUMMY1 switched off: no one-window line"
    grep -q "monitors: the Rift's monitor came: HMD window full screen on DUMMY1" run.log ||
        bad "DUMMY1 switched on again: no two-window line"
    view_on_rift replugged.png "DUMMY1 switched off and on"
    grep -q 'sample_age_ms_p99=' run.log || bad "no sample age p99 in the summary"
    grep -q 'keys: ui_toggles=1 ' run.log || bad "the F1 press was not counted"
else
    # script: t=... ui_redraws=N ...: N must rise between steps (1 s or more apart; 2 or more a second even with
    # the machine loaded 4 times over, none while the log's clock stood still before issue 28).
    grep '^script:' run.log | sed 's/.*ui_redraws=\([0-9]*\).*/\1/' > redraws.txt
    [ "$(wc -l < redraws.txt)" -eq 9 ] || bad "expected 9 script lines"
    awk 'NR > 1 && $1 <= prev { print "FAIL: the UI redraws went from " prev " to " $1 " (step " NR ")"; bad = 1 }
         { prev = $1 } END { exit bad }' redraws.txt || fail=1
    grep '^script: t=[0-9.]* s 7:report' run.log | grep -q 'at_end=1' || bad "not at the end of the log at 7 s"
    grep '^script: t=[0-9.]* s 9:report' run.log | grep -q 'playing=1 at_end=0' ||
        bad "Play at the end did not start the log again"
    grep -q 'end_banner_draws=[1-9]' run.log || bad "the end-of-log banner was never drawn"
fi
[ $fail -eq 0 ] && echo "PASS: $mode"
exit $fail
