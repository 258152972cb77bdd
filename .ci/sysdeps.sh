#!/usr/bin/env bash
# Install Xvfb and Qt's xcb libraries where missing (Debian, as root). Harmless elsewhere.
set -u
pkgs="xvfb libxcb-icccm4 libxcb-image0 libxcb-keysyms1 libxcb-randr0 libxcb-render-util0 libxcb-xinerama0 libxcb-xkb1 libxkbcommon-x11-0 libxcb-shape0 libxcb-cursor0 libgl1 libegl1 libglx-mesa0 libegl-mesa0 libfontconfig1 libdbus-1-3 libglib2.0-0 libx11-xcb1 libxrender1 libxkbcommon0 libxi6 libsm6 libice6 libfreetype6"
missing=""
if command -v dpkg-query >/dev/null 2>&1; then
  for p in $pkgs; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing="$missing $p"
  done
fi
[ -z "$missing" ] && exit 0
if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null 2>&1; then
  echo "sysdeps: missing$missing (install them as root; window tests need Xvfb)" >&2
  exit 0
fi
echo "sysdeps: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >/dev/null && apt-get install -y -qq --no-install-recommends $missing >/dev/null
