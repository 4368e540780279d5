#!/usr/bin/env python3
"""Writes scenes/meshes/pool-water.obj: the wavy water surface of scenes/pool.ron.

A deterministic height field over the square [-1, 1]^2 (x, z) at height 0.75, displaced by a fixed
sum of five sine waves (amplitude about 0.02), as an N x N grid of quads split into triangles
(default 64 x 64, 8192 triangles). Triangles run counter-clockwise seen from above, so the front
side (the outside of the water, `Glass` ior 1.33) faces +y. No randomness: the same command always
writes the same file.

    python3 scenes/tools/pool_water.py            # writes scenes/meshes/pool-water.obj
    python3 scenes/tools/pool_water.py --n 32 -o /tmp/water.obj
"""
import argparse
import math
import os

# (amplitude, wave vector kx, kz, phase): a few crossing swells, no randomness.
WAVES = [
    (0.010, 7.0, 3.0, 0.3),
    (0.007, -4.0, 8.0, 1.1),
    (0.005, 11.0, -6.0, 2.0),
    (0.004, -13.0, -9.0, 0.7),
    (0.003, 17.0, 14.0, 4.2),
]
LEVEL = 0.75


def height(x, z):
    return LEVEL + sum(a * math.sin(kx * x + kz * z + p) for a, kx, kz, p in WAVES)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=64, help="quads per side")
    ap.add_argument("-o", "--output", default=os.path.join(here, "..", "meshes", "pool-water.obj"))
    args = ap.parse_args()
    n = args.n
    lines = [f"# pool-water.obj: {n}x{n} wavy water surface, written by scenes/tools/pool_water.py --n {n}"]
    for j in range(n + 1):
        z = -1.0 + 2.0 * j / n
        for i in range(n + 1):
            x = -1.0 + 2.0 * i / n
            lines.append(f"v {x:.5f} {height(x, z):.5f} {z:.5f}")

    def idx(i, j):
        return j * (n + 1) + i + 1

    for j in range(n):
        for i in range(n):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            # Seen from above (+y) with x right and z toward the viewer, a -> d -> c runs counter-clockwise.
            lines.append(f"f {a} {d} {c}")
            lines.append(f"f {a} {c} {b}")
    with open(args.output, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
