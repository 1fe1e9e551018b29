#!/usr/bin/env bash
# Ray casting side by side with the Embree 4 yardstick (../shared/tools/embree_raycast.py,
# needs `pip install embreex numpy`): for each mesh, ROUNDS rounds of caustic then Embree,
# alternating so both see the same machine load; prints the median of each and their ratio
# as a markdown table: primary rays, incoherent rays (one random hemisphere ray from each primary
# hit, the yardstick's --incoherent), BVH build. Checks that both see the same rays: equal primary
# hit fractions, and incoherent ray counts and hit fractions within HIT_TOL (the directions are
# random in each, from different generators). Single thread unless THREADS is set (Embree then
# forks THREADS workers).
#
# usage: scripts/raycast_vs_embree.sh [MESH.obj ...]   (default: the four meshes of issue 9)
# env:   ROUNDS (3), THREADS (1), CAUSTIC (target/release/caustic), EMBREE (the yardstick),
#        HIT_TOL (0.005)
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=${ROUNDS:-3}
THREADS=${THREADS:-1}
CAUSTIC=${CAUSTIC:-target/release/caustic}
EMBREE=${EMBREE:-../shared/tools/embree_raycast.py}
ASSETS=${ASSETS:-../shared/assets}
HIT_TOL=${HIT_TOL:-0.005}
if [ $# -eq 0 ]; then
  set -- "$ASSETS/bunny.obj" "$ASSETS/dragon_res3.obj" "$ASSETS/bunny_100k.obj" "$ASSETS/dragon_res2.obj"
fi
[ -x "$CAUSTIC" ] || { echo "no $CAUSTIC: run cargo build --release first" >&2; exit 1; }

median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
field() { sed -nE "s/.*$1=([0-9.]+).*/\1/p" | head -1; }

echo "| mesh | triangles | caustic Mrays/s | Embree Mrays/s | ratio | caustic incoherent Mrays/s | Embree incoherent Mrays/s | incoherent ratio | incoherent hits caustic / Embree | caustic build ms | Embree build ms | caustic BVH bytes/tri |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
status=0
for mesh in "$@"; do
  c=(); e=(); inc=(); einc=(); cb=(); eb=()
  for _ in $(seq "$ROUNDS"); do
    out=$("$CAUSTIC" bench raycast "$mesh" --threads "$THREADS")
    c+=("$(echo "$out" | grep 'primary rays' | sed -E 's/.*: ([0-9.]+) Mrays.*/\1/')")
    inc+=("$(echo "$out" | grep 'incoherent' | sed -E 's/.*: ([0-9.]+) Mrays.*/\1/')")
    cb+=("$(echo "$out" | field bvh_build | sed 's/ms//')")
    tris=$(echo "$out" | field tris)
    bytes=$(echo "$out" | sed -nE 's/memory: BVH ([0-9.]+) bytes.*/\1/p')
    chits=$(echo "$out" | field hits)
    cinc_rays=$(echo "$out" | sed -nE 's/.*incoherent \(([0-9]+) rays.*/\1/p')
    cinc_hits=$(echo "$out" | sed -nE 's/.*incoherent .*, ([0-9.]+) hit\).*/\1/p')
    eout=$(python3 "$EMBREE" "$mesh" --procs "$THREADS" --incoherent)
    e+=("$(echo "$eout" | grep 'RESULT.*process: ' | sed -E 's/.*: ([0-9.]+) Mrays.*/\1/')")
    einc+=("$(echo "$eout" | grep 'RESULT.*incoherent' | sed -E 's/.*: ([0-9.]+) Mrays.*/\1/')")
    eb+=("$(echo "$eout" | field bvh_build | sed 's/ms//')")
    ehits=$(echo "$eout" | field hits)
    einc_rays=$(echo "$eout" | sed -nE 's/.*incoherent.*\(([0-9]+) rays.*/\1/p')
    einc_hits=$(echo "$eout" | sed -nE 's/.*incoherent.*, ([0-9.]+) hit\).*/\1/p')
  done
  if [ "$chits" != "$ehits" ] || [ "$cinc_rays" != "$einc_rays" ] ||
    ! awk -v a="$cinc_hits" -v b="$einc_hits" -v t="$HIT_TOL" 'BEGIN {d = a - b; exit !(d <= t && -d <= t)}'; then
    echo "$(basename "$mesh"): rays differ: primary hits $chits vs $ehits, incoherent rays $cinc_rays vs $einc_rays, incoherent hits $cinc_hits vs $einc_hits" >&2
    status=1
  fi
  cm=$(median "${c[@]}"); em=$(median "${e[@]}"); im=$(median "${inc[@]}"); eim=$(median "${einc[@]}")
  printf '| %s | %s | %s | %s | %.2f | %s | %s | %.2f | %s / %s | %s | %s | %s |\n' "$(basename "$mesh" .obj)" "$tris" \
    "$cm" "$em" "$(echo "$cm / $em" | bc -l)" "$im" "$eim" "$(echo "$im / $eim" | bc -l)" \
    "$cinc_hits" "$einc_hits" "$(median "${cb[@]}")" "$(median "${eb[@]}")" "$bytes"
done
exit $status
