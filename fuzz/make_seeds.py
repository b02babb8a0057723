#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes the seed corpus of the fuzz targets (fuzz/corpus/<target>/). Run it again after
changing the pipeline fuzzer's encoding; its output is committed so that builds need no Python.

Seeds are small on purpose: libFuzzer mutates them thousands of times a second."""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


# Shapes: (points, faces), faces counter-clockwise seen from outside.
TETRA = ([(1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1)], [(0, 1, 2), (0, 3, 1), (0, 2, 3), (1, 3, 2)])
CUBE_QUADS = ([(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)],
              [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)])
OCTA = ([(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)],
        [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)])


def icosahedron():
    t = (1 + 5 ** 0.5) / 2
    p = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
         (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
         (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    return p, f


def torus(rings=6, sides=4, big=2.0, small=0.8):
    p = []
    for i in range(rings):
        a = 2 * math.pi * i / rings
        for j in range(sides):
            b = 2 * math.pi * j / sides
            r = big + small * math.cos(b)
            p.append((r * math.cos(a), r * math.sin(a), small * math.sin(b)))
    f = []
    for i in range(rings):
        for j in range(sides):
            a, b = i * sides + j, ((i + 1) % rings) * sides + j
            c, d = ((i + 1) % rings) * sides + (j + 1) % sides, i * sides + (j + 1) % sides
            f += [(a, b, c), (a, c, d)]
    return p, f


def grid(n=3):
    p = [(x - n / 2, y - n / 2, 0.3 * math.sin(x + y)) for y in range(n + 1) for x in range(n + 1)]
    f = []
    for y in range(n):
        for x in range(n):
            a = y * (n + 1) + x
            f += [(a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)]
    return p, f


def triangles(faces):
    out = []
    for f in faces:
        out += [(f[0], f[i], f[i + 1]) for i in range(1, len(f) - 1)]
    return out


def off(shape):
    p, f = shape
    s = "OFF\n%d %d 0\n" % (len(p), len(f))
    s += "".join("%g %g %g\n" % v for v in p)
    return s + "".join("%d %s\n" % (len(x), " ".join(map(str, x))) for x in f)


def obj(shape, materials=None):
    p, f = shape
    s = "# seed\n" + "".join("v %g %g %g\n" % v for v in p)
    for i, x in enumerate(f):
        if materials:
            s += "usemtl %s\ng %s\n" % (materials[i], materials[i])
        s += "f %s\n" % " ".join(str(k + 1) for k in x)
    return s


def ply_ascii(shape, labels=None):
    p, f = shape
    s = "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n" % len(p)
    s += "element face %d\nproperty list uchar int vertex_indices\n" % len(f)
    if labels:
        s += "property int label\n"
    s += "end_header\n" + "".join("%g %g %g\n" % v for v in p)
    for i, x in enumerate(f):
        s += "%d %s%s\n" % (len(x), " ".join(map(str, x)), " %d" % labels[i] if labels else "")
    return s


def ply_binary(shape):
    p, f = shape
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
            % (len(p), len(f))).encode()
    body = b"".join(struct.pack("<3f", *v) for v in p)
    body += b"".join(struct.pack("<B%di" % len(x), len(x), *x) for x in f)
    return head + body


def stl_ascii(shape):
    p, f = shape
    s = "solid seed\n"
    for x in triangles(f):
        s += " facet normal 0 0 0\n  outer loop\n"
        s += "".join("   vertex %g %g %g\n" % p[k] for k in x)
        s += "  endloop\n endfacet\n"
    return s + "endsolid seed\n"


def stl_binary(shape):
    p, f = shape
    t = triangles(f)
    out = b"seed".ljust(80, b" ") + struct.pack("<I", len(t))
    for x in t:
        out += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *p[k]) for k in x) + b"\0\0"
    return out


def pipeline_bytes(shapes):
    """The pipeline fuzzer's encoding: vertex count − 4, 3 bytes per vertex ((b − 128) / 16),
    3 bytes per triangle. Several shapes become one soup (several components)."""
    points, faces = [], []
    for p, f in shapes:
        base = len(points)
        points += p
        faces += [tuple(base + k for k in x) for x in triangles(f)]
    assert 4 <= len(points) <= 32 and len(faces) <= 96
    q = lambda c: max(0, min(255, int(round(c * 16 + 128))))
    out = bytes([len(points) - 4])
    out += b"".join(bytes([q(c) for c in v]) for v in points)
    return out + b"".join(bytes(x) for x in faces)


def scaled(shape, s, shift=(0, 0, 0)):
    p, f = shape
    return [tuple(s * c + d for c, d in zip(v, shift)) for v in p], f


def main():
    ico = icosahedron()
    write("off", "tetrahedron.off", off(TETRA))
    write("off", "cube_quads.off", off(CUBE_QUADS))
    write("off", "icosahedron.off", off(ico))
    write("off", "coff.off", "COFF\n4 4 0\n" + "".join("%g %g %g 255 0 0 255\n" % v for v in TETRA[0]) +
          "".join("3 %d %d %d\n" % x for x in TETRA[1]))
    write("obj", "octahedron.obj", obj(OCTA))
    write("obj", "cube_materials.obj", obj(CUBE_QUADS, ["red", "red", "blue", "blue", "green", "green"]))
    write("obj", "slashes.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\n"
          "f 1/1/1 3/1/1 2/1/1\nf 1//1 2//1 4//1\nf -4 -1 -2\nf 2 3 4\n")
    write("ply", "tetrahedron_labels.ply", ply_ascii(TETRA, [0, 0, 1, 1]))
    write("ply", "octahedron_binary.ply", ply_binary(OCTA))
    write("ply", "cube_quads.ply", ply_ascii(CUBE_QUADS))
    write("stl", "tetrahedron_ascii.stl", stl_ascii(TETRA))
    write("stl", "octahedron_binary.stl", stl_binary(OCTA))
    write("pipeline", "tetrahedron", pipeline_bytes([scaled(TETRA, 2)]))
    write("pipeline", "cube", pipeline_bytes([scaled(CUBE_QUADS, 2)]))
    write("pipeline", "octahedron", pipeline_bytes([scaled(OCTA, 3)]))
    write("pipeline", "icosahedron", pipeline_bytes([scaled(ico, 2)]))
    write("pipeline", "torus", pipeline_bytes([torus()]))
    write("pipeline", "open_grid", pipeline_bytes([scaled(grid(), 1.5)]))
    write("pipeline", "two_tetrahedra", pipeline_bytes([TETRA, scaled(TETRA, 1, (4, 0, 0))]))
    # A fin: a triangle glued to one edge of the octahedron (a non-manifold edge).
    p, f = scaled(OCTA, 3)
    write("pipeline", "octahedron_fin", pipeline_bytes([(p + [(0, 0, 0)], f + [(0, 2, 6)])]))


if __name__ == "__main__":
    main()
