#!/bin/sh
# A throwaway X server with two monitors, for the two-window demo's tests and for trying it without a Rift:
# Xorg with the dummy driver (xserver-xorg-video-dummy; scripts/setup.sh installs it) on a free display number,
# DUMMY0 1920x1080 at 0,0 (the primary, the desktop) and DUMMY1 1280x800 at 1920,0 (a DK1's panel).
#
#   scripts/x-two-monitors.sh -- CMD [ARGS...]   runs CMD with DISPLAY set to the server, then stops the server;
#                                                exits with CMD's status (2 for bad usage, 3 when no server starts)
#
# The server is stopped on every exit of this script (CMD failing, a signal), and its files removed. Xorg needs
# root here (as in the CI container) or a setup that lets a user start it.
set -u

usage() { echo "usage: $0 -- CMD [ARGS...]" >&2; exit 2; }
[ "${1:-}" = "--" ] || usage
shift
[ $# -ge 1 ] || usage
command -v Xorg >/dev/null 2>&1 || { echo "$0: Xorg not found (scripts/setup.sh installs it)" >&2; exit 3; }

work=$(mktemp -d "${TMPDIR:-/tmp}/riftlab-x2.XXXXXX") || exit 3
server=""
cleanup() {
    if [ -n "$server" ] && kill -0 "$server" 2>/dev/null; then
        kill "$server" 2>/dev/null
        i=0
        while kill -0 "$server" 2>/dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
        kill -9 "$server" 2>/dev/null
        wait "$server" 2>/dev/null
    fi
    rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

cat > "$work/xorg.conf" <<'CONF'
Section "ServerFlags"
    Option "AutoAddDevices" "false"
    Option "AutoAddGPU" "false"
    Option "DontVTSwitch" "true"
EndSection
Section "Device"
    Identifier "dummy"
    Driver "dummy"
    VideoRam 256000
EndSection
Section "Monitor"
    Identifier "monitor"
    HorizSync 5.0 - 1000.0
    VertRefresh 5.0 - 200.0
EndSection
Section "Screen"
    Identifier "screen"
    Device "dummy"
    Monitor "monitor"
    DefaultDepth 24
    SubSection "Display"
        Depth 24
        Virtual 3200 1080
    EndSubSection
EndSection
CONF

# A free display number in :20-:89 (xvfb-run -a takes :99 and up, so the two never race for one), and a server that
# is ours: when another server takes the number between the check and Xorg's own lock, Xorg exits and the next
# number is tried; xrandr counts only while our Xorg is alive (else it may be talking to that other server).
server=""
for n in $(seq 20 89); do
    [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ] && continue
    Xorg ":$n" -config "$work/xorg.conf" -logfile "$work/Xorg.log" -noreset -nolisten tcp >"$work/Xorg.out" 2>&1 &
    server=$!
    export DISPLAY=":$n"
    i=0
    until kill -0 "$server" 2>/dev/null && xrandr >/dev/null 2>&1 && kill -0 "$server" 2>/dev/null; do
        kill -0 "$server" 2>/dev/null || break
        if [ $i -ge 100 ]; then
            echo "$0: Xorg did not answer on :$n in 10 s; its log:" >&2
            tail -n 20 "$work/Xorg.log" "$work/Xorg.out" >&2 2>/dev/null
            exit 3
        fi
        sleep 0.1
        i=$((i + 1))
    done
    kill -0 "$server" 2>/dev/null && break
    wait "$server" 2>/dev/null
    server=""
done
if [ -z "$server" ]; then
    echo "$0: Xorg could not start on any display in :20-:89; the last log:" >&2
    tail -n 20 "$work/Xorg.log" "$work/Xorg.out" >&2 2>/dev/null
    exit 3
fi

xrandr --newmode 1280x800_60 83.50 1280 1352 1480 1680 800 803 809 831 -hsync +vsync &&
    xrandr --addmode DUMMY1 1280x800_60 &&
    xrandr --output DUMMY0 --mode 1920x1080 --primary &&
    xrandr --output DUMMY1 --mode 1280x800_60 --right-of DUMMY0 || {
    echo "$0: xrandr could not set up the two monitors" >&2
    exit 3
}
# The server answers the last xrandr before every client sees the new outputs: wait until they are listed.
i=0
until [ "$(xrandr --listmonitors 2>/dev/null | head -n 1)" = "Monitors: 2" ] && xrandr | grep -q '^DUMMY1 connected 1280x800+1920+0'; do
    [ $i -lt 50 ] || { echo "$0: the second monitor did not appear" >&2; exit 3; }
    sleep 0.1
    i=$((i + 1))
done
sleep 0.5

"$@"
