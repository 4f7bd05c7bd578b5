#!/usr/bin/env python3
"""Writes a large test scene: a closed room whose floor is a wavy terrain of N triangles
(2·n·n for an n×n grid) under a ceiling light, for radmesh's scale test. stdlib only.

usage: make_large_scene.py OUT.obj [TRIANGLES]   (default 1 000 000; the MTL is written beside)
"""
import math
import os
import sys


def main() -> None:
    out = sys.argv[1]
    triangles = int(sys.argv[2]) if len(sys.argv) > 2 else 1_000_000
    n = max(2, int(math.ceil(math.sqrt(triangles / 2))))
    size, height = 10.0, 4.0
    mtl = os.path.splitext(out)[0] + ".mtl"
    with open(mtl, "w") as f:
        f.write("newmtl ground\nKd 0.5 0.5 0.5\n\nnewmtl wall\nKd 0.7 0.7 0.7\n\n"
                "newmtl light\nKd 0.0 0.0 0.0\nKe 10 10 10\n")
    with open(out, "w") as f:
        f.write(f"# radmesh scale test: {2 * n * n} terrain triangles + room\n")
        f.write(f"mtllib {os.path.basename(mtl)}\n")
        # Terrain: gentle waves, so neighbouring triangles are not coplanar (no vertex sharing
        # shortcuts) but stay well-shaped. Vertices row-major, (n+1)² of them.
        for j in range(n + 1):
            z = size * j / n
            for i in range(n + 1):
                x = size * i / n
                y = 0.05 * math.sin(1.3 * x) * math.cos(0.9 * z)
                f.write(f"v {x:.6f} {y:.6f} {-z:.6f}\n")
        f.write("usemtl ground\n")
        row = n + 1
        for j in range(n):
            for i in range(n):
                a = j * row + i + 1
                b, c, d = a + 1, a + row + 1, a + row
                f.write(f"f {a} {b} {c}\nf {a} {c} {d}\n")
        base = row * row
        # Walls and ceiling (normals inward) and a light just below the ceiling, facing down.
        s, h = size, height
        corners = [(0, -0.2, 0), (s, -0.2, 0), (s, -0.2, -s), (0, -0.2, -s),
                   (0, h, 0), (s, h, 0), (s, h, -s), (0, h, -s)]
        for p in corners:
            f.write(f"v {p[0]} {p[1]} {p[2]}\n")
        f.write("usemtl wall\n")
        quads = [(1, 5, 6, 2), (2, 6, 7, 3), (3, 7, 8, 4), (4, 8, 5, 1), (5, 8, 7, 6)]
        for q in quads:
            f.write("f " + " ".join(str(base + k) for k in q) + "\n")
        l0, l1 = 0.4 * s, 0.6 * s
        y = h - 0.01
        for p in [(l0, y, -l0), (l1, y, -l0), (l1, y, -l1), (l0, y, -l1)]:
            f.write(f"v {p[0]} {p[1]} {p[2]}\n")
        f.write("usemtl light\n")
        f.write(f"f {base + 9} {base + 12} {base + 11} {base + 10}\n")


if __name__ == "__main__":
    main()
