#!/usr/bin/env bash
# Starts the real viewer binary in a real window under Xvfb, waits for it to learn and draw
# the textured arm, takes a screenshot of the screen (ImageMagick's `import`) and checks that
# it is not blank: thousands of colours (text, the sleeve texture, antialiased outlines) and
# the canvas background covering a large part of the screen. Needs xvfb and imagemagick, and
# a Vulkan driver for wgpu (mesa-vulkan-drivers' lavapipe where there is no GPU).
#
#   scripts/viewer_smoke.sh [BINARY] [SCREENSHOT]
#   (defaults: target/debug/exsets-viewer, target/viewer-smoke.png)
set -euo pipefail

bin=${1:-target/debug/exsets-viewer}
shot=${2:-target/viewer-smoke.png}
display=:${EXSETS_SMOKE_DISPLAY:-97}
# shellcheck source=scripts/xvfb_viewer.sh
source "$(dirname "$0")/xvfb_viewer.sh"
start_viewer --samples 600 --play

# The canvas background, theme::BACKGROUND.
background='(24,26,30'
for _ in $(seq 1 90); do
  sleep 1
  if ! kill -0 "$viewer" 2>/dev/null; then
    echo "viewer smoke: the viewer exited early:" >&2
    cat "$log" >&2
    exit 1
  fi
  DISPLAY=$display import -window root "$shot" 2>/dev/null || continue
  colours=$(convert "$shot" -format %k info:)
  bg=$(convert "$shot" -format %c histogram:info:- | { grep -F "$background" || true; } | awk -F: '{s += $1} END {print s + 0}')
  total=$((1280 * 900))
  # A learned, playing viewer: the textured arm and the panel's text give thousands of
  # colours; the canvas is about 40 % of the screen.
  if [ "$colours" -ge 2000 ] && [ $((bg * 100 / total)) -ge 20 ]; then
    echo "viewer smoke: ok ($colours colours, background $((bg * 100 / total)) % of the screen; $shot)"
    exit 0
  fi
done
echo "viewer smoke: the screen stayed blank or incomplete (${colours:-?} colours, background ${bg:-?} px); log:" >&2
cat "$log" >&2
exit 1
