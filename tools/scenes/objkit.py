"""Tiny OBJ/MTL writer shared by the scene generators (stdlib only).

Faces are given as corner lists plus the normal they must have; the writer checks the
right-hand-rule (Newell) normal against it and fails loudly if the order is wrong, so every
generated scene has its lit side where the generator says.
"""
import math
import os


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def newell(points):
    """Newell's vector: twice the area times the unit normal for a planar polygon."""
    n = [0.0, 0.0, 0.0]
    for i, p in enumerate(points):
        q = points[(i + 1) % len(points)]
        c = cross(p, q)
        n = [n[k] + c[k] for k in range(3)]
    return tuple(n)


def fmt(x):
    """Shortest text that round-trips; integers without a trailing .0."""
    if float(x).is_integer():
        return str(int(x))
    return repr(float(x))


class ObjBuilder:
    """Collects vertices, faces and materials; vertices are shared within one `surface` key."""

    def __init__(self, name, header_lines):
        self.name = name
        self.header = list(header_lines)
        self.vertices = []
        self.index = {}
        self.groups = []  # (group name, material, [faces])
        self.materials = []  # (name, kd, ke, comment)

    def material(self, name, kd, ke=(0, 0, 0), comment=None):
        self.materials.append((name, kd, ke, comment))

    def group(self, name, material):
        self.groups.append((name, material, []))

    def vertex(self, p, surface):
        key = (surface, tuple(round(c, 9) for c in p))
        if key not in self.index:
            self.vertices.append(p)
            self.index[key] = len(self.vertices)
        return self.index[key]

    def face(self, points, normal, surface, flip_ok=False):
        """Adds a polygon whose right-hand normal must point along `normal`.

        flip_ok=False asserts the given order is already right (used for measured data);
        flip_ok=True reverses the corners when needed.
        """
        n = newell(points)
        if dot(n, normal) <= 0:
            if not flip_ok:
                raise SystemExit(f"{self.name}: face {points} has normal {n}, expected along {normal}")
            points = list(reversed(points))
        self.groups[-1][2].append([self.vertex(p, surface) for p in points])

    def patch_count(self):
        return sum(len(g[2]) for g in self.groups)

    def write(self, folder):
        mtl = self.name + ".mtl"
        with open(os.path.join(folder, self.name + ".obj"), "w", newline="\n") as f:
            for line in self.header:
                f.write(f"# {line}\n" if line else "#\n")
            f.write(f"mtllib {mtl}\n")
            for p in self.vertices:
                f.write("v " + " ".join(fmt(c) for c in p) + "\n")
            for gname, material, faces in self.groups:
                f.write(f"g {gname}\nusemtl {material}\n")
                for face in faces:
                    f.write("f " + " ".join(str(i) for i in face) + "\n")
        with open(os.path.join(folder, mtl), "w", newline="\n") as f:
            f.write(f"# Materials for {self.name}.obj. Kd = diffuse reflectance, Ke = emitted RADIANCE\n")
            f.write("# (radmesh's emitted radiosity is E = pi * Ke).\n")
            for name, kd, ke, comment in self.materials:
                f.write("\n")
                if comment:
                    f.write(f"# {comment}\n")
                f.write(f"newmtl {name}\n")
                f.write("Kd " + " ".join(fmt(c) for c in kd) + "\n")
                if any(c > 0 for c in ke):
                    f.write("Ke " + " ".join(fmt(c) for c in ke) + "\n")


def box_faces(builder, lo, hi, surface, skip=()):
    """Adds the faces of an axis-aligned box with outward normals; `skip` names faces to omit
    ('-y' for a box standing on the floor, '+y' for a leg under a table top)."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    faces = {
        "-x": ([(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)], (-1, 0, 0)),
        "+x": ([(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)], (1, 0, 0)),
        "-y": ([(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)], (0, -1, 0)),
        "+y": ([(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)], (0, 1, 0)),
        "-z": ([(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)], (0, 0, -1)),
        "+z": ([(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)], (0, 0, 1)),
    }
    for key, (pts, n) in faces.items():
        if key not in skip:
            builder.face(pts, n, surface=(surface, key))


def ceiling_with_panel(builder, width, height, depth, panel):
    """Adds a ceiling y = height over [0, width] x [0, depth] as four quads around a ceiling
    panel (x0, x1, z0, z1) and the panel itself, in groups "ceiling" and "lamp" of the
    materials so named: no T-junction inside a patch."""
    lx0, lx1, lz0, lz1 = panel
    W, H, D = width, height, depth
    builder.group("ceiling", "ceiling")
    for pts in ([(0, H, 0), (W, H, 0), (W, H, lz0), (0, H, lz0)],
                [(0, H, lz1), (W, H, lz1), (W, H, D), (0, H, D)],
                [(0, H, lz0), (lx0, H, lz0), (lx0, H, lz1), (0, H, lz1)],
                [(lx1, H, lz0), (W, H, lz0), (W, H, lz1), (lx1, H, lz1)]):
        builder.face(pts, (0, -1, 0), "ceiling", flip_ok=True)
    builder.group("lamp", "lamp")
    builder.face([(lx0, H, lz0), (lx1, H, lz0), (lx1, H, lz1), (lx0, H, lz1)], (0, -1, 0), "lamp", flip_ok=True)


def camera_line(position, target, up, vfov):
    d = sub(target, position)
    length = math.sqrt(dot(d, d))
    d = tuple(c / length for c in d)
    values = list(position) + [round(c, 6) for c in d] + list(up) + [vfov]
    return "radmesh camera " + " ".join(fmt(v) for v in values)


def data_dir():
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "data", "scenes"))
