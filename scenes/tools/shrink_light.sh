#!/usr/bin/env bash
# The shrinking-light measurement of specular manifold sampling on water-tank: for each light side
# (millimetres; the power stays the same, see shrink_light.py), a reference by pt --manifold over
# REF seconds (kept when its file exists), then pt --manifold and bdpt --no-manifold over T seconds each on one thread, and their relative MSE
# against the reference (`caustic compare`). The reference is not independent of pt --manifold:
# its own error (about T / REF of the measured one for pt --manifold) is part of both figures.
#   scenes/tools/shrink_light.sh target/release/caustic /tmp/shrink 400 40 4
set -euo pipefail
bin=$1; out=$2; shift 2
T=${T:-10}; REF=${REF:-60}; RES=${RES:-64}
here=$(cd "$(dirname "$0")" && pwd)
python3 "$here/shrink_light.py" --out "$out" --res "$RES" "$@" > /dev/null
for side in "$@"; do
    scene="$out/water-tank-light-${side}mm.ron"
    ref="$out/ref-${side}.exr"
    if [ ! -f "$ref" ]; then
        "$bin" render "$scene" --integrator pt --manifold --time "$REF" --threads 1 --seed 100 \
            --allow-outside-paths --quiet -o "$ref" 2>&1 | grep -E "^rendered" || true
    fi
    for run in "pt --manifold" "bdpt --no-manifold"; do
        tag=$(echo "$run" | tr -d ' -')
        "$bin" render "$scene" --integrator $run --time "$T" --threads 1 --seed 1 --allow-outside-paths \
            --quiet -o "$out/$tag-$side.exr" 2>&1 | grep -E "^rendered" || true
        echo "light ${side} mm, $run: $("$bin" compare "$out/$tag-$side.exr" "$ref" | tr '\n' ' ')"
    done
done
