#!/usr/bin/env python3
"""Writes the two PLY meshes of scenes/sunlit.ron, made here and free of third-party data:

- scenes/meshes/icosphere.ply: a once-subdivided icosahedron on the unit sphere (42 vertices, 80
  faces), ASCII, with per-vertex normals pointing straight out (the smooth sphere's): the scene asks
  for `normals: Face`, which ignores them and shows the facets.
- scenes/meshes/cylinder.ply: a closed cylinder of radius 1 from y = -1 to y = 1 with 48 sides,
  binary little-endian, no normals; the rim vertices are shared by the side and the caps, so the
  scene's `normals: Smooth(40)` smooths across the sides (7.5 degrees apart) and keeps the rims
  creased (90 degrees).

Every face runs counter-clockwise seen from outside. Standard library only; run from anywhere:
python3 scenes/tools/sunlit_meshes.py
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
MESHES = os.path.join(os.path.dirname(HERE), "meshes")


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def icosphere():
    t = (1.0 + math.sqrt(5.0)) / 2.0
    verts = [normalize(v) for v in [
        (-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0),
        (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
        (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1),
    ]]
    faces = [
        (0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11),
        (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8),
        (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9),
        (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1),
    ]
    midpoints = {}

    def mid(a, b):
        key = (min(a, b), max(a, b))
        if key not in midpoints:
            pa, pb = verts[a], verts[b]
            verts.append(normalize(tuple((x + y) / 2 for x, y in zip(pa, pb))))
            midpoints[key] = len(verts) - 1
        return midpoints[key]

    out = []
    for a, b, c in faces:
        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        out += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    return verts, out


def write_icosphere(path):
    verts, faces = icosphere()
    lines = [
        "ply", "format ascii 1.0", "comment made by scenes/tools/sunlit_meshes.py",
        f"element vertex {len(verts)}", "property float x", "property float y", "property float z",
        "property float nx", "property float ny", "property float nz",
        f"element face {len(faces)}", "property list uchar int vertex_indices", "end_header",
    ]
    lines += [" ".join(f"{c:.6f}" for c in v + v) for v in verts]
    lines += [f"3 {a} {b} {c}" for a, b, c in faces]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def cylinder(sides=48):
    verts = []
    for y in (-1.0, 1.0):
        for i in range(sides):
            phi = 2.0 * math.pi * i / sides
            verts.append((math.cos(phi), y, math.sin(phi)))
    bottom, top = len(verts), len(verts) + 1
    verts += [(0.0, -1.0, 0.0), (0.0, 1.0, 0.0)]
    faces = []
    for i in range(sides):
        j = (i + 1) % sides
        b0, b1, t0, t1 = i, j, sides + i, sides + j
        # Side quad as two triangles, outward; phi grows from +x towards +z.
        faces += [(b0, t1, b1), (b0, t0, t1)]
        faces += [(top, t1, t0), (bottom, b0, b1)]
    return verts, faces


def write_cylinder(path):
    verts, faces = cylinder()
    header = (
        "ply\nformat binary_little_endian 1.0\ncomment made by scenes/tools/sunlit_meshes.py\n"
        f"element vertex {len(verts)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    body = b"".join(struct.pack("<3f", *v) for v in verts)
    body += b"".join(struct.pack("<B3i", 3, *f) for f in faces)
    with open(path, "wb") as f:
        f.write(header.encode("ascii") + body)


def check_outward(verts, faces, centre):
    """Every face's normal (counter-clockwise order) points away from the centre."""
    for a, b, c in faces:
        pa, pb, pc = verts[a], verts[b], verts[c]
        e1 = [pb[k] - pa[k] for k in range(3)]
        e2 = [pc[k] - pa[k] for k in range(3)]
        n = (e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0])
        m = [(pa[k] + pb[k] + pc[k]) / 3 - centre[k] for k in range(3)]
        assert sum(n[k] * m[k] for k in range(3)) > 0, (a, b, c)


if __name__ == "__main__":
    check_outward(*icosphere(), (0, 0, 0))
    check_outward(*cylinder(), (0, 0, 0))
    write_icosphere(os.path.join(MESHES, "icosphere.ply"))
    write_cylinder(os.path.join(MESHES, "cylinder.ply"))
