#!/usr/bin/env bash
# Browser tests need a Chromium. Playwright cannot download its own here, so use Debian's
# (/usr/bin/chromium, or CHROMIUM_PATH), installing it when we are root and it is missing.
set -euo pipefail
bin="${CHROMIUM_PATH:-/usr/bin/chromium}"
if [ -x "$bin" ]; then exit 0; fi
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
  echo "ensure-browser: installing Debian's chromium (once)…" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends chromium >/dev/null
  exit 0
fi
echo "ensure-browser: no Chromium at $bin. Install one (e.g. 'sudo apt-get install chromium') or set CHROMIUM_PATH." >&2
exit 1
