#!/usr/bin/env python3
"""Writes scenes/meshes/water-tank.obj: the water of scenes/water-tank.ron, a closed volume standing
on the tank's floor.

The water fills x in [-0.8, 0.8], z in [-0.5, 0.5] from the floor (y = 0) up to a wavy surface at
height about 0.6 (a fixed sum of four sine waves, amplitude about 0.015), as an N x M grid of quads
split into triangles (default 64 x 40), closed by four flat vertical sides built on the surface's
border vertices; the floor is the open bottom. Every face winds counter-clockwise seen from outside,
so the front side (outside, `Glass` ior 1.33) faces out. Shading normals are written per vertex: the
height field's exact normal on the surface, the flat normal on the sides (their vertices are not
shared with the surface, so nothing is averaged across the edge). No randomness: the same command
always writes the same file.

    python3 scenes/tools/water_tank.py            # writes scenes/meshes/water-tank.obj
"""
import argparse
import math
import os

# (amplitude, wave vector kx, kz, phase).
WAVES = [
    (0.006, 9.0, 4.0, 0.4),
    (0.004, -5.0, 11.0, 1.3),
    (0.003, 14.0, -7.0, 2.2),
    (0.002, -17.0, -12.0, 0.9),
]
LEVEL = 0.6
X, Z = 0.8, 0.5


def height(x, z):
    return LEVEL + sum(a * math.sin(kx * x + kz * z + p) for a, kx, kz, p in WAVES)


def normal(x, z):
    dx = sum(a * kx * math.cos(kx * x + kz * z + p) for a, kx, kz, p in WAVES)
    dz = sum(a * kz * math.cos(kx * x + kz * z + p) for a, kx, kz, p in WAVES)
    l = math.sqrt(dx * dx + 1.0 + dz * dz)
    return (-dx / l, 1.0 / l, -dz / l)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=64, help="quads along x")
    ap.add_argument("--m", type=int, default=40, help="quads along z")
    ap.add_argument("-o", "--output", default=os.path.join(here, "..", "meshes", "water-tank.obj"))
    args = ap.parse_args()
    n, m = args.n, args.m
    out = [f"# water-tank.obj: {n}x{m} wavy water volume, written by scenes/tools/water_tank.py --n {n} --m {m}"]
    count = [0]

    def vertex(p, nrm):
        out.append(f"v {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}")
        out.append(f"vn {nrm[0]:.6f} {nrm[1]:.6f} {nrm[2]:.6f}")
        count[0] += 1
        return count[0]

    def face(a, b, c):
        out.append(f"f {a}//{a} {b}//{b} {c}//{c}")

    xs = [-X + 2 * X * i / n for i in range(n + 1)]
    zs = [-Z + 2 * Z * j / m for j in range(m + 1)]
    top = [[vertex((x, height(x, z), z), normal(x, z)) for x in xs] for z in zs]
    for j in range(m):
        for i in range(n):
            a, b, c, d = top[j][i], top[j][i + 1], top[j + 1][i + 1], top[j + 1][i]
            # Seen from above with x right and z towards the viewer, a -> d -> c is counter-clockwise.
            face(a, d, c)
            face(a, c, b)

    def side(border, nrm):
        """A vertical strip under the border points (in order, counter-clockwise seen from outside)."""
        upper = [vertex(p, nrm) for p in border]
        lower = [vertex((p[0], 0.0, p[2]), nrm) for p in border]
        for k in range(len(border) - 1):
            face(lower[k], lower[k + 1], upper[k + 1])
            face(lower[k], upper[k + 1], upper[k])

    pt = lambda x, z: (x, height(x, z), z)
    # Front (z = +Z, faces +z): x increasing is counter-clockwise seen from +z.
    side([pt(x, Z) for x in xs], (0.0, 0.0, 1.0))
    side([pt(x, -Z) for x in reversed(xs)], (0.0, 0.0, -1.0))
    side([pt(X, z) for z in reversed(zs)], (1.0, 0.0, 0.0))
    side([pt(-X, z) for z in zs], (-1.0, 0.0, 0.0))
    with open(args.output, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
