#!/usr/bin/env bash
# Renders the README's feature pictures (docs/features/*.png) from their scenes, one thread each at
# low priority, and prints each render's CPU time. Metropolis (mlt) converges these two soonest: at
# equal CPU time BDPT leaves grain in the caustics and the path tracer fireflies from the sun. The commands below are the ones the README
# quotes; each picture is the PNG preview `caustic render` writes beside its EXR (the EXRs are
# dropped). Run from anywhere after `cargo build --release`:
#   scripts/docs_renders.sh [CAUSTIC_BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/release/caustic}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
mkdir -p docs/features

# render NAME ARGS...: renders scenes/NAME.ron with ARGS into docs/features/NAME.png.
render() {
    local name=$1
    shift
    /usr/bin/time -f "$name: %U s user, %e s elapsed" \
        nice -n 10 "$bin" render "scenes/$name.ron" -o "$out/$name.exr" --threads 1 --quiet "$@" >/dev/null
    cp "$out/$name.png" "docs/features/$name.png"
}

# A glass sphere under an HDR sky map casting the sun's caustic on an image-textured floor.
render env-glass --integrator mlt --mutations-per-pixel 768
# Sun and constant sky, glass in water, PLY meshes with face and crease-smoothed normals, named
# metals (smooth, GGX, Beckmann), plastics, a checker; fov_axis X and a Gaussian pixel filter.
render sunlit --integrator mlt --mutations-per-pixel 512
