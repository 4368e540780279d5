#!/usr/bin/env python3
"""Writes scenes/meshes/ring.obj: the `ring` object alone out of yuphin/Lumen's scenes/caustics.obj.

Keeps the ring's vertices, normals and faces (polygons as in the source; tobj triangulates them),
renumbered from 1, and nothing else (no texture coordinates, no other objects).

    python3 scenes/tools/extract_ring.py ../shared/scenes-data/lumen-ring-glass-caustics/caustics.obj
"""
import os
import sys


def main():
    src = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "meshes", "ring.obj")
    v, vn, faces, obj = [], [], [], None
    for line in open(src):
        t = line.split()
        if not t:
            continue
        if t[0] == "o":
            obj = t[1]
        elif t[0] == "v":
            v.append((obj, t[1:4]))
        elif t[0] == "vn":
            vn.append((obj, t[1:4]))
        elif t[0] == "f" and obj == "ring":
            faces.append(t[1:])
    vmap, nmap, lines = {}, {}, ["# ring.obj: the 'ring' object of yuphin/Lumen scenes/caustics.obj (MIT), see NOTICE.md"]
    body = []
    for f in faces:
        out_f = []
        for c in f:
            parts = c.split("/")
            vi = int(parts[0])
            ni = int(parts[2]) if len(parts) > 2 and parts[2] else None
            if vi not in vmap:
                vmap[vi] = len(vmap) + 1
                body.append(("v", v[vi - 1][1]))
            if ni is not None and ni not in nmap:
                nmap[ni] = len(nmap) + 1
                body.append(("vn", vn[ni - 1][1]))
            out_f.append(f"{vmap[vi]}//{nmap[ni]}" if ni is not None else f"{vmap[vi]}")
        body.append(("f", out_f))
    vs = [" ".join(["v"] + x) for k, x in body if k == "v"]
    ns = [" ".join(["vn"] + x) for k, x in body if k == "vn"]
    fs = [" ".join(["f"] + x) for k, x in body if k == "f"]
    with open(out, "w") as o:
        o.write("\n".join(lines + vs + ns + fs) + "\n")
    xs = [[float(a) for a in v[i - 1][1]] for i in vmap]
    print(f"{len(vs)} vertices, {len(fs)} faces; bounds", [min(p[k] for p in xs) for k in range(3)], [max(p[k] for p in xs) for k in range(3)])


if __name__ == "__main__":
    main()
