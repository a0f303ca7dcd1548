#!/usr/bin/env bash
# Installs every Debian 12 package riftlab needs to build, run and test. Idempotent; uses sudo when not root.
set -euo pipefail

packages=(
    build-essential cmake ninja-build pkg-config git
    libeigen3-dev libglm-dev libglfw3-dev libosmesa6-dev libgl-dev libhidapi-dev libimgui-dev libstb-dev
    catch2 python3-glad zlib1g-dev libdeflate-dev libcli11-dev nlohmann-json3-dev
    xvfb x11-utils xauth imagemagick clang clang-format
    xserver-xorg-core xserver-xorg-video-dummy x11-xserver-utils xdotool openbox
    help2man dpkg-dev file lintian
)

if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#packages[@]} packages already installed"
    exit 0
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
