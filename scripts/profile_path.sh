#!/usr/bin/env bash
# Where an integrator's time goes (the path tracer's by default): `perf record` of one single-threaded render, then the
# functions with the largest share of samples (self time, inlined callees folded in).
# Needs Debian's linux-perf (`apt-get install -y linux-perf`).
#
# usage: scripts/profile_path.sh SCENE.toml [SPP (16)] [TOP (12)]
# env:   CAUSTIC (target/release/caustic), INTEGRATOR (path; any of `caustic render --integrator`)
set -euo pipefail
cd "$(dirname "$0")/.."
scene=$1; spp=${2:-16}; top=${3:-12}
CAUSTIC=${CAUSTIC:-target/release/caustic}
data=$(mktemp /tmp/caustic-perf.XXXXXX)
trap 'rm -f "$data" "$data.exr"' EXIT
perf record -q -F 999 -o "$data" "$CAUSTIC" render "$scene" -o "$data.exr" --spp "$spp" \
    --threads 1 --integrator "${INTEGRATOR:-path}" 2>&1 | grep -E 'render [0-9.]+ s' | sed -E 's/.*(render [0-9.]+ s.*)/\1/'
# Lines are "share  command  object  [.] symbol"; sum the shares of each symbol (a function
# can appear twice when two copies are inlined in different callers).
perf report -i "$data" --no-children --stdio -g none 2>/dev/null | grep -E '^ +[0-9.]+%' |
    awk '{ share = $1; sub(/%/, "", share); $1 = $2 = $3 = $4 = ""; sub(/^ +/, "");
           gsub(/<|>/, ""); s[$0] += share } END { for (k in s) printf "%6.2f%%  %s\n", s[k], k }' |
    sort -rn | head -n "$top"
