# Sourced by viewer_smoke.sh and viewer_timing.sh: starts Xvfb on $display (1280 × 900) and
# `start_viewer ARGS...` starts $bin in it with its stderr and stdout in $log; both are
# stopped, and the temporary files removed, when the sourcing script exits.
log=$(mktemp)
runtime=$(mktemp -d)
chmod 700 "$runtime"

Xvfb "$display" -screen 0 1280x900x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
viewer=
cleanup() {
  [ -n "$viewer" ] && kill "$viewer" 2>/dev/null || true
  kill "$xvfb" 2>/dev/null || true
  rm -rf "$runtime" "$log" "$log.ms"
}
trap cleanup EXIT
sleep 1

start_viewer() {
  DISPLAY=$display XDG_RUNTIME_DIR=$runtime "$bin" "$@" >"$log" 2>&1 &
  viewer=$!
}
