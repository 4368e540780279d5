#!/usr/bin/env bash
# Renders every suite scene with pt and bdpt (--spp 4) and mlt (--mutations-per-pixel 8) at fixed
# seeds on 2 threads and prints one SHA-256 per EXR. A change meant to leave every image as it is
# (a refactor) must print the same lines before and after:
#   scripts/golden.sh target/release/caustic > before.txt   # on the old build
#   scripts/golden.sh target/release/caustic | diff before.txt -
set -euo pipefail
bin=${1:-target/release/caustic}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cd "$(dirname "$0")/.."
for scene in scenes/*.ron; do
    name=$(basename "$scene" .ron)
    for integrator in pt bdpt mlt; do
        if [ "$integrator" = mlt ]; then budget=(--mutations-per-pixel 8); else budget=(--spp 4); fi
        "$bin" render "$scene" -o "$out/$name-$integrator.exr" --integrator "$integrator" "${budget[@]}" \
            --seed 7 --threads 2 --quiet > /dev/null 2>&1
        echo "$(sha256sum < "$out/$name-$integrator.exr" | cut -d' ' -f1)  $name-$integrator"
    done
done
