# Sourced by the scripts that drive the window under Xvfb: a fresh state folder (so no
# earlier session's settings reach the app), a free display with Xvfb on it, and a trap that
# stops the app (its pid in $app) and Xvfb and removes the folder on exit. Sets $state.
state=$(mktemp -d)
export XDG_STATE_HOME="$state" XDG_DATA_HOME="$state" XDG_CONFIG_HOME="$state"
export DISPLAY=:$((80 + RANDOM % 9))
Xvfb "$DISPLAY" -screen 0 1280x800x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
trap 'kill ${app:-} $xvfb 2>/dev/null || true; rm -rf "$state"' EXIT
sleep 1
