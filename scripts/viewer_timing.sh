#!/usr/bin/env bash
# Measures the viewer's UI time per frame (the wall-clock time of its UI pass, which includes
# any wait for a core while the renderer's threads hold both) while the hand is dragged, and
# prints how long learning took: starts the binary
# under Xvfb with --timing, waits until the model is learned, drags the hand with the real
# pointer (xdotool: press, then 600 moves along a loop over the canvas, release) and reports
# the median and p90 of the passes that moved the hand. Needs xvfb, xdotool and a Vulkan
# driver (lavapipe where there is no GPU).
#
#   scripts/viewer_timing.sh [BINARY]     (default: target/release/exsets-viewer)
set -euo pipefail

bin=${1:-target/release/exsets-viewer}
display=:${EXSETS_TIMING_DISPLAY:-96}
# shellcheck source=scripts/xvfb_viewer.sh
source "$(dirname "$0")/xvfb_viewer.sh"
start_viewer --timing
for _ in $(seq 1 120); do
  grep -q "exsets-viewer: learned" "$log" && break
  kill -0 "$viewer" 2>/dev/null || { cat "$log" >&2; exit 1; }
  sleep 0.5
done
grep "exsets-viewer: learned" "$log" || { echo "the viewer did not learn in time" >&2; exit 1; }
sleep 1

export DISPLAY=$display
# The window opens at the screen's top left; the canvas is its left 800 × 800 px.
xdotool mousemove 400 400 mousedown 1
for i in $(seq 0 599); do
  read -r x y < <(awk -v i="$i" 'BEGIN { t = i / 600 * 6.2832 * 2;
    printf "%d %d\n", 400 + 250 * cos(t), 400 + 180 * sin(2 * t) }')
  xdotool mousemove "$x" "$y"
  sleep 0.01
done
xdotool mouseup 1
sleep 0.5

grep "(moved)" "$log" | awk '{print $3}' | sort -g > "$log.ms"
n=$(wc -l < "$log.ms")
[ "$n" -ge 50 ] || { echo "only $n dragged frames logged" >&2; cat "$log" | tail >&2; exit 1; }
median=$(awk -v n="$n" 'NR == int((n + 1) / 2) {print}' "$log.ms")
p90=$(awk -v n="$n" 'NR == int(n * 0.9) {print}' "$log.ms")
echo "viewer UI time per dragged frame: median $median ms, p90 $p90 ms ($n frames, $bin)"
