#!/usr/bin/env python3
"""Writes test hands made from the shipped ones (tests/data/hands/). Deterministic, standard
library only.

  sah_metres_meshes/  The Schunk SAH in metres with every collision shape a mesh (binary
                      STL): boxes exactly, cylinders as 32-sided prisms, spheres as
                      icospheres, all inscribed in the primitives they stand for. Each mesh
                      carries its primitive's pose in its vertices (the <collision> origin is
                      the link frame), so its frame lies off the geometry, as in URDFs
                      exported from CAD. Its folder is a ROS package (package.xml).
  sah_package_uris/   The same hand, its URDF in another folder, every mesh referenced as
                      package://sah_metres_meshes/meshes/...: found as the sibling package.

    python3 scripts/generate_test_hands.py          # from the repository root
"""
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from generate_objects import write_stl_binary as write_stl  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCALE = 0.001  # mm -> m


def box(sx, sy, sz):
    v = [(x * sx / 2, y * sy / 2, z * sz / 2) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    # Corners indexed 4x + 2y + z over {0, 1}; faces outward, counter-clockwise.
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    t = []
    for a, b, c, d in quads:
        t += [(a, b, c), (a, c, d)]
    return v, t


def cylinder(r, length, sides=32):
    h = length / 2
    v = [(0.0, 0.0, -h), (0.0, 0.0, h)]
    for i in range(sides):
        a = 2 * math.pi * i / sides
        v += [(r * math.cos(a), r * math.sin(a), -h), (r * math.cos(a), r * math.sin(a), h)]
    t = []
    for i in range(sides):
        j = (i + 1) % sides
        lo_i, hi_i, lo_j, hi_j = 2 + 2 * i, 3 + 2 * i, 2 + 2 * j, 3 + 2 * j
        t += [(lo_i, lo_j, hi_j), (lo_i, hi_j, hi_i), (0, lo_j, lo_i), (1, hi_i, hi_j)]
    return v, t


def icosphere(r, subdivisions=2):
    p = (1 + math.sqrt(5)) / 2
    v = [(-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0), (0, -1, p), (0, 1, p), (0, -1, -p),
         (0, 1, -p), (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1)]
    v = [tuple(c / math.sqrt(sum(x * x for x in q)) for c in q) for q in v]
    t = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(subdivisions):
        mid = {}

        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                q = [(v[a][k] + v[b][k]) / 2 for k in range(3)]
                n = math.sqrt(sum(x * x for x in q))
                v.append(tuple(x / n for x in q))
                mid[key] = len(v) - 1
            return mid[key]

        t2 = []
        for a, b, c in t:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            t2 += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        t = t2
    return [tuple(r * x for x in q) for q in v], t


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def numbers(text):
    return [float(x) for x in text.split()]


def fmt(values):
    return " ".join(repr(round(x, 12)) for x in values)


def scale_origin(element):
    origin = element.find("origin")
    if origin is not None and "xyz" in origin.attrib:
        origin.set("xyz", fmt([x * SCALE for x in numbers(origin.get("xyz"))]))


def sah_metres_meshes():
    src = os.path.join(ROOT, "hands", "schunk_sah")
    out = os.path.join(ROOT, "tests", "data", "hands", "sah_metres_meshes")
    os.makedirs(os.path.join(out, "meshes"), exist_ok=True)
    tree = ET.parse(os.path.join(src, "schunk_sah.urdf"))
    robot = tree.getroot()
    robot.set("name", "sah_metres_meshes")
    for joint in robot.iter("joint"):
        scale_origin(joint)
    for link in robot.iter("link"):
        name = link.get("name")
        for kind in ("collision", "visual"):
            for i, element in enumerate(link.findall(kind)):
                origin = element.find("origin")
                xyz = numbers(origin.get("xyz", "0 0 0")) if origin is not None else [0, 0, 0]
                rpy = numbers(origin.get("rpy", "0 0 0")) if origin is not None else [0, 0, 0]
                geometry = element.find("geometry")
                shape = geometry[0]
                if shape.tag == "box":
                    v, t = box(*numbers(shape.get("size")))
                elif shape.tag == "cylinder":
                    v, t = cylinder(float(shape.get("radius")), float(shape.get("length")))
                elif shape.tag == "sphere":
                    v, t = icosphere(float(shape.get("radius")))
                else:
                    raise SystemExit(f"{name}: unexpected {shape.tag}")
                R = rpy_matrix(*rpy)
                placed = [tuple(SCALE * (sum(R[r][c] * p[c] for c in range(3)) + xyz[r])
                                for r in range(3)) for p in v]
                file = f"{name}_{kind}_{i}.stl"
                write_stl(os.path.join(out, "meshes", file), placed, t)
                geometry.remove(shape)
                ET.SubElement(geometry, "mesh", {"filename": f"meshes/{file}"})
                if origin is not None:
                    element.remove(origin)
    ET.indent(tree, space="  ")
    tree.write(os.path.join(out, "sah_metres_meshes.urdf"), encoding="unicode", xml_declaration=False)
    with open(os.path.join(out, "package.xml"), "w") as f:
        f.write('<?xml version="1.0"?>\n<package format="3">\n  <name>sah_metres_meshes</name>\n'
                '  <version>0.1.0</version>\n  <description>Prehensile test hand: the SAH in metres '
                'with mesh collision geometry.</description>\n  <maintainer email="none@example.org">'
                'Prehensile</maintainer>\n  <license>MIT</license>\n</package>\n')

    # The same URDF elsewhere, through package:// URIs.
    uris = os.path.join(ROOT, "tests", "data", "hands", "sah_package_uris")
    os.makedirs(uris, exist_ok=True)
    robot.set("name", "sah_package_uris")
    for mesh in robot.iter("mesh"):
        mesh.set("filename", "package://sah_metres_meshes/" + mesh.get("filename"))
    tree.write(os.path.join(uris, "sah_package_uris.urdf"), encoding="unicode", xml_declaration=False)

    with open(os.path.join(src, "schunk_sah.hand.json")) as f:
        hand = json.load(f)
    hand["name"] = "sah_metres_meshes"
    hand["description"] = ("Test hand: the Schunk SAH in metres with mesh collision geometry "
                           "(scripts/generate_test_hands.py).")
    hand["urdf"] = "sah_metres_meshes.urdf"
    hand["length_unit"] = "m"
    for finger in hand["fingers"]:
        c = finger["contact"]
        c["point"] = [x * SCALE for x in c["point"]]
        c["pad"]["center"] = [x * SCALE for x in c["pad"]["center"]]
        c["pad"]["radius"] *= SCALE
    hand["joint_stiffness"] = {k: v * SCALE for k, v in hand["joint_stiffness"].items()}
    hand["torque_limits"] = {k: v * SCALE for k, v in hand["torque_limits"].items()}
    with open(os.path.join(out, "sah_metres_meshes.hand.json"), "w") as f:
        json.dump(hand, f, indent=2)
        f.write("\n")
    hand["name"] = "sah_package_uris"
    hand["description"] = ("Test hand: sah_metres_meshes through package:// URIs "
                           "(scripts/generate_test_hands.py).")
    hand["urdf"] = "sah_package_uris.urdf"
    with open(os.path.join(uris, "sah_package_uris.hand.json"), "w") as f:
        json.dump(hand, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    sah_metres_meshes()
