#!/usr/bin/env bash
# Browser tests need a Chromium, and the face test makes its fake-camera video with ffmpeg.
# Playwright cannot download its own browser here, so use Debian's (/usr/bin/chromium, or
# CHROMIUM_PATH), installing what is missing with apt-get when we are root.
set -euo pipefail
bin="${CHROMIUM_PATH:-/usr/bin/chromium}"
need=()
[ -x "$bin" ] || need+=(chromium)
command -v ffmpeg >/dev/null 2>&1 || need+=(ffmpeg)
[ ${#need[@]} -eq 0 ] && exit 0
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
  echo "ensure-browser: installing Debian's ${need[*]} (once)…" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
  exit 0
fi
echo "ensure-browser: missing ${need[*]}. Install them (e.g. 'sudo apt-get install ${need[*]}'), or set CHROMIUM_PATH to a Chromium." >&2
exit 1
