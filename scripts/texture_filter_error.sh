#!/usr/bin/env bash
# Texture filtering's error at low sample counts (issue 30): relMSE against a reference of
# REF_SPP samples rendered with today's point lookups (`texture_filter = "nearest"` on every
# textured material), for each filter at each sample count, one seed. The scene's own
# integrator, or INTEGRATOR's (docs/performance.md's table of the default scene: whitted),
# 2 threads.
#
# usage: scripts/texture_filter_error.sh SCENE.toml [SPP list ("1 4 16 64")] [FILTERS]
# env:   CAUSTIC (target/release/caustic), REF_SPP (1024), OUT (/tmp/texture-filter-error),
#        INTEGRATOR (the scene's)
set -euo pipefail
cd "$(dirname "$0")/.."
scene=$1; spps=${2:-1 4 16 64}; filters=${3:-nearest bilinear trilinear ewa}
CAUSTIC=${CAUSTIC:-target/release/caustic}; REF_SPP=${REF_SPP:-1024}
OUT=${OUT:-/tmp/texture-filter-error}; mkdir -p "$OUT"
integrator=(); [ -n "${INTEGRATOR:-}" ] && integrator=(--integrator "$INTEGRATOR")
name=$(basename "$scene" .toml); dir=$(dirname "$scene")
# Copies beside the scene (its texture paths are relative to its folder), one per filter.
copies=()
trap 'rm -f "${copies[@]}"' EXIT
for f in $filters nearest; do
    copy="$dir/.${name}_$f.toml"; copies+=("$copy")
    sed "s/^texture\( *\)= \(.*\)$/texture\1= \2\ntexture_filter = \"$f\"/" "$scene" > "$copy"
done
ref="$OUT/${name}_ref_${REF_SPP}.exr"
[ -f "$ref" ] || "$CAUSTIC" render "$dir/.${name}_nearest.toml" --spp "$REF_SPP" --seed 99 \
    --threads 2 "${integrator[@]}" -o "$ref" > /dev/null
printf "%-10s" "spp"; for f in $filters; do printf "%14s" "$f"; done; echo
for n in $spps; do
    printf "%-10s" "$n"
    for f in $filters; do
        img="$OUT/${name}_${f}_${n}.exr"
        "$CAUSTIC" render "$dir/.${name}_$f.toml" --spp "$n" --seed 1 --threads 2 "${integrator[@]}" -o "$img" > /dev/null
        e=$("$CAUSTIC" compare "$img" "$ref" | sed -E 's/relMSE ([^ ]+).*/\1/')
        printf "%14s" "$e"
    done
    echo
done
