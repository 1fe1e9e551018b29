#!/usr/bin/env bash
# Starts the app under Xvfb on the built-in default scene, waits for several passes, takes a
# screenshot and checks that the viewport is not blank. Usage: scripts/gui_smoke.sh BINARY OUT.png
set -euo pipefail
bin=${1:?binary}
out=${2:-/tmp/caustic-gui.png}
state=$(mktemp -d)
export XDG_STATE_HOME="$state" XDG_DATA_HOME="$state" XDG_CONFIG_HOME="$state"
display=:$((90 + RANDOM % 9))
Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
trap 'kill $app $xvfb 2>/dev/null || true; rm -rf "$state"' EXIT
sleep 1
DISPLAY=$display LIBGL_ALWAYS_SOFTWARE=1 "$bin" > "$state/app.log" 2>&1 &
app=$!
sleep "${SMOKE_WAIT:-10}"
if ! kill -0 $app 2>/dev/null; then
    echo "gui smoke: the app exited early:"; cat "$state/app.log"; exit 1
fi
DISPLAY=$display import -window root "$out"
# The viewport is the area right of the 360 px side panel, below the menu, above the status bar.
spread=$(convert "$out" -crop 800x600+420+80 -colorspace Gray -format "%[fx:standard_deviation]" info:)
mean=$(convert "$out" -crop 800x600+420+80 -colorspace Gray -format "%[fx:mean]" info:)
echo "gui smoke: screenshot $out, viewport mean $mean, spread $spread"
awk -v s="$spread" -v m="$mean" 'BEGIN { exit !(s > 0.05 && m > 0.05) }' || { echo "gui smoke: the viewport looks blank"; exit 1; }
