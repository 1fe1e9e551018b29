#!/usr/bin/env bash
# Screenshots of the viewer's views under Xvfb, driven with xdotool as a user would: the
# default scene against a reference rendered here (256 spp, another seed), in the split view,
# the relMSE heat map with the convergence plot, and zoomed in with the pixel inspector.
# Needs Xvfb, xdotool and ImageMagick. Usage: scripts/viewer_screenshots.sh BINARY OUT_DIR
# SCENE=path.toml for another scene, REFERENCE="render flags" for its reference (default
# "--spp 256 --seed 99"), ZOOM_AT="x y" for the screen point to zoom about, ZOOM_STEPS for how
# many wheel steps.
set -euo pipefail
bin=${1:?binary}
out=${2:?output directory}
mkdir -p "$out"
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=scripts/xvfb_session.sh
source "$root/scripts/xvfb_session.sh"
scene=${SCENE:-$root/scenes/default.toml}
# shellcheck disable=SC2086
"$bin" render "$scene" -o "$state/reference.exr" ${REFERENCE:---spp 256 --seed 99} | head -1
LIBGL_ALWAYS_SOFTWARE=1 "$bin" "$scene" --reference "$state/reference.exr" \
    > "$state/app.log" 2>&1 &
app=$!
shot() { sleep "$1"; import -window root "$out/$2"; echo "$out/$2"; }
# The view opens split (render | reference) once the reference is in; the cursor moved off
# the image once the window is there.
sleep 3
xdotool mousemove 200 760 mousemove_relative 1 1
shot 5 viewer_split.png
# View > relMSE heat map, then View > Convergence plot.
xdotool mousemove 90 12 click 1; sleep 0.5; xdotool mousemove 148 232 click 1; sleep 0.5
xdotool mousemove 90 12 click 1; sleep 0.5; xdotool mousemove 150 278 click 1; sleep 0.5
xdotool key Escape; xdotool mousemove 200 760
shot 12 viewer_heatmap_convergence.png
# Close the plot; View > Render; zoom in about the mirror ball's rim with Ctrl+scroll and
# leave the cursor there for the inspector.
xdotool mousemove 358 33 click 1; sleep 0.3
xdotool mousemove 90 12 click 1; sleep 0.5; xdotool mousemove 120 186 click 1; sleep 0.5
# shellcheck disable=SC2086
xdotool mousemove ${ZOOM_AT:-903 458}
# Without a window manager the window has the keyboard only once told so.
xdotool search --name '^caustic' windowfocus --sync 2>/dev/null || true
xdotool keydown Control_L; for i in $(seq 1 "${ZOOM_STEPS:-5}"); do xdotool click 4; sleep 0.05; done; xdotool keyup Control_L
shot 3 viewer_zoom_inspector.png
