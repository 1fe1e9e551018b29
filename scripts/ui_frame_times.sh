#!/usr/bin/env bash
# Measures the window's frame times on the full dragon (scenes/dragon_full.toml) under Xvfb:
# while it loads and renders, then while it recompiles after a geometry edit (the dragon
# selected in the scene tree and its Translate Y dragged, as a user would with the mouse).
# The app's CAUSTIC_PROFILE_UI lines are printed with the moments of the edit.
# Needs Xvfb, xdotool, bc and ImageMagick. Usage: scripts/ui_frame_times.sh BINARY [OUT_DIR]
set -euo pipefail
bin=${1:?binary}
out=${2:-/tmp/caustic-ui-frames}
mkdir -p "$out"
scene=$(cd "$(dirname "$0")/.." && pwd)/scenes/dragon_full.toml
# shellcheck source=scripts/xvfb_session.sh
source "$(dirname "$0")/xvfb_session.sh"
start=$(date +%s.%N)
CAUSTIC_PROFILE_UI=1 LIBGL_ALWAYS_SOFTWARE=1 "$bin" "$scene" > "$out/app.log" 2>&1 &
app=$!
since() { echo "$(date +%s.%N) - $start" | bc; }
sleep "${RENDER_WAIT:-30}"
import -window root "$out/rendering.png"
echo "edit at $(since) s: select the dragon, drag its Translate Y"
xdotool mousemove 36 84 click 1
sleep 1
xdotool mousemove 139 272 mousedown 1
for i in $(seq 1 20); do xdotool mousemove_relative 2 0; sleep 0.05; done
xdotool mouseup 1
echo "edit done at $(since) s"
sleep "${EDIT_WAIT:-30}"
import -window root "$out/after_edit.png"
kill $app
wait $app 2>/dev/null || true
cat "$out/app.log"
