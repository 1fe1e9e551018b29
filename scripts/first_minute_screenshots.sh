#!/usr/bin/env bash
# The window as a new user first sees it: `caustic` opened on a scene (the built-in default
# without one) under Xvfb, screenshots at 2 s and 10 s after the launch.
# Needs Xvfb, xdotool and ImageMagick. Usage: scripts/first_minute_screenshots.sh BINARY OUT_DIR [SCENE]
set -euo pipefail
bin=${1:?binary}
out=${2:?output directory}
scene=${3:-}
mkdir -p "$out"
# shellcheck source=scripts/xvfb_session.sh
source "$(dirname "$0")/xvfb_session.sh"
# shellcheck disable=SC2086
LIBGL_ALWAYS_SOFTWARE=1 "$bin" $scene > "$state/app.log" 2>&1 &
app=$!
# The cursor off the image once the window is there, so that the inspector does not
# cover it.
sleep 1.5
xdotool mousemove 200 760 mousemove_relative 1 1
sleep 0.5
import -window root "$out/first_minute_2s.png"
echo "$out/first_minute_2s.png"
sleep 8
import -window root "$out/first_minute_10s.png"
echo "$out/first_minute_10s.png"
