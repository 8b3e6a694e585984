#!/usr/bin/python3
"""Generate third-party-style obstacle meshes, the scenes that use them, and the cube fixtures.

Run with Debian's interpreter and nothing but the standard library:

    /usr/bin/python3 scripts/make_mesh_scenes.py                  # write into the repository
    /usr/bin/python3 scripts/make_mesh_scenes.py --out-dir /tmp/x # write elsewhere (tests)
    /usr/bin/python3 scripts/make_mesh_scenes.py --check          # only re-check what is there

Every run writes the same bytes: the only randomness is `random.Random(seed)` with fixed seeds,
fed through + - * / and sqrt only (no trigonometry, so no libm differences), and no file carries a
time stamp (the COLLADA `<created>`/`<modified>` elements, which the 1.4.1 schema requires, hold a
fixed date). After writing, every file is read back from disk and checked (`check_all`); `--check`
runs those checks alone on an existing tree. Exit status 0 = all checks pass, 1 = a check failed.

The meshes imitate what modelling tools export, warts included: triangle soups (no shared
vertices, each triangle has three vertices of its own), double-sided sheets (every face twice, once
with each winding), zero-area triangles (three collinear points), huge and tiny triangles mixed.
Units are metres and +y is up in every file unless said otherwise.

Meshes, written to OUT_DIR/meshes/ (OUT_DIR defaults to the repository's scenes/):

plate_hole.dae
    COLLADA 1.4.1 (<unit meter="1"/>, Y_UP), one <geometry> instanced by one node with an identity
    matrix. A zero-thickness square sheet in the plane x = 0, y and z in [-1.2, 1.2], with a
    square hole |y| < 0.18, |z| < 0.18 (0.36 m across; the ball's rest diameter is 0.5 m, so it
    has to squeeze). The sheet is one grid, 9 intervals in y (4 of 0.255 m, the 0.36 m hole row,
    4 of 0.255 m) by 5 in z (2 of 0.51 m, the hole column, 2 of 0.51 m), the hole being the middle
    cell, each cell split along the same diagonal: 44 cells = 88 triangles, plus 2 zero-area
    triangles lying on the hole's edges (y = -0.18 and z = +0.18), i.e. 90 front triangles
    (normal +x). The back side repeats all 90 with the opposite winding (normal -x): 180
    triangles, 540 unshared vertices.

bug_trap.stl
    Binary STL. A hollow cubic room, outer [-0.8, 0.8]^3, inner [-0.7, 0.7]^3 (walls 0.1 m),
    with an exit tunnel through the +x wall: inner cross-section |y| < 0.2, |z| < 0.2 (0.4 m),
    running from its mouth inside the room at x = 0.3 to the outside face x = 0.8 (0.5 m long).
    Inside the room the tunnel is a tube with 0.1 m walls (|y|, |z| < 0.3, x in [0.3, 0.7])
    standing on the +x wall, a re-entrant "bug trap" opening. The solid is a union of cells of one
    global grid (x: -0.8 -0.7 0.3 0.7 0.8; y and z: -0.8 -0.7 -0.3 -0.2 0.2 0.3 0.7 0.8); every
    face between a solid cell and an empty one is emitted as 2 outward-wound triangles, so once
    the soup is welded by exact coordinates it is ONE closed, consistently outward-wound
    2-manifold (genus 0: the cavity opens to the outside through the tunnel). Volume
    1.6^3 - 1.4^3 - 0.1*0.4^2 + 0.4*(0.6^2 - 0.4^2) = 1.416 m^3. `check_bug_trap` verifies
    this: every undirected edge used by exactly 2 faces in opposite directions, every vertex a
    single fan, one connected component, Euler characteristic 2, positive signed volume.

office_maze.obj
    Wavefront OBJ triangle soup (all `v` lines, then `f` lines, each face with its own three new
    1-based vertices). An office floor plan on x, z in [-3, 3]: zero-thickness vertical walls from
    y = 0 to y = 1 (no floor). 4 outer walls and 8 inner walls make three 2 m wide east-west bands
    split at x = 0 into six rooms, joined by 0.8 m doorways into one serpentine route (see
    MAZE_DOORWAYS). Each wall is a grid of quads, round(length / 0.25) columns by 2 rows, 2
    triangles per quad, single-sided (outer walls face inward): 600 triangles, plus one zero-area
    triangle on the top edge of each of the 12 walls = 612 triangles.

clutter_floor.stl
    Binary STL, mixed triangle sizes: a floor of 2 huge triangles (x, z in [-20, 20] at y = 0,
    normal +y) and 100 000 small triangles (edges 1-3 cm, random orientation and winding) whose
    vertices lie in x in [-2, 2], 0.65 <= |z| <= 2 and y in (0, 0.3]: a clear corridor |z| < 0.6
    runs along x through the patch. About 5 MB.

Test fixtures, written to tests/geometry/data/ (or FIXTURES_DIR): the same unit cube (side 1 m,
centred at the origin, 12 triangles wound counter-clockwise seen from outside, 8 shared vertices
where the format has an index list) in every format: cube.obj, cube_ascii.stl, cube_binary.stl
(STL cannot share vertices: 36), cube.ply (ASCII, 8 vertices, 12 triangles), cube.off, cube.dae
(COLLADA, meter 1, Y_UP), cube.gltf (glTF 2.0, embedded base64 buffer: float32 VEC3 POSITION with
min/max, uint16 SCALAR indices), cube.glb (the same as binary glTF), and cube_cm_zup.dae: the same
cube in centimetres (<unit meter="0.01"/>, coordinates +-50) with Z_UP. Its vertex i is
(100 x, -100 z, 100 y) for vertex (x, y, z) of cube.dae, so an importer that scales by `meter` and
converts Z-up to Y-up the usual way ((x, y, z) -> (x, z, -y), a -90 degree turn about x, as Blender
and Assimp do) gets back exactly cube.dae's vertices, in the same order, with the same triangles.

Scenes, written to OUT_DIR/: plate_hole.yaml, bug_trap.yaml, office_maze.yaml and
clutter_floor.yaml (their comments give the geometry; SCENES below holds the numbers).
"""

import argparse
import base64
import json
import math
import random
import struct
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
GENERATOR = "scripts/make_mesh_scenes.py"

# --- numbers shared by the meshes, the scenes and the checks ----------------------------------

BALL_RADIUS = 0.25
PLATE_HALF = 1.2
HOLE_HALF = 0.18
PLATE_Y = [-1.2, -0.945, -0.69, -0.435, -0.18, 0.18, 0.435, 0.69, 0.945, 1.2]
PLATE_Z = [-1.2, -0.69, -0.18, 0.18, 0.69, 1.2]
PLATE_ZERO_AREA = [
    ((0.0, -0.18, -0.18), (0.0, -0.18, 0.0), (0.0, -0.18, 0.18)),  # on the hole's edge y = -0.18
    ((0.0, -0.18, 0.18), (0.0, 0.0, 0.18), (0.0, 0.18, 0.18)),  # on the hole's edge z = +0.18
]

TRAP_X = [-0.8, -0.7, 0.3, 0.7, 0.8]
TRAP_YZ = [-0.8, -0.7, -0.3, -0.2, 0.2, 0.3, 0.7, 0.8]
TRAP_VOLUME = 1.6 ** 3 - 1.4 ** 3 - 0.1 * 0.4 ** 2 + 0.4 * (0.6 ** 2 - 0.4 ** 2)

MAZE_HALF = 3.0
MAZE_HEIGHT = 1.0
MAZE_COLUMN = 0.25  # target quad width along a wall
MAZE_ROWS = 2
# (name, (x0, z0), (x1, z1)); the quads' normal is (-dz, 0, dx): the outer walls face inward.
MAZE_WALLS = [
    ("outer_south", (-3.0, -3.0), (3.0, -3.0)),
    ("outer_east", (3.0, -3.0), (3.0, 3.0)),
    ("outer_north", (3.0, 3.0), (-3.0, 3.0)),
    ("outer_west", (-3.0, 3.0), (-3.0, -3.0)),
    ("band_wall_south", (-3.0, -1.0), (2.2, -1.0)),  # z = -1, open at x in [2.2, 3]
    ("band_wall_north", (-2.2, 1.0), (3.0, 1.0)),  # z = +1, open at x in [-3, -2.2]
    ("split_south_a", (0.0, -3.0), (0.0, -2.4)),  # x = 0, door z in [-2.4, -1.6]
    ("split_south_b", (0.0, -1.6), (0.0, -1.0)),
    ("split_middle_a", (0.0, -1.0), (0.0, -0.4)),  # x = 0, door z in [-0.4, 0.4]
    ("split_middle_b", (0.0, 0.4), (0.0, 1.0)),
    ("split_north_a", (0.0, 1.0), (0.0, 1.6)),  # x = 0, door z in [1.6, 2.4]
    ("split_north_b", (0.0, 2.4), (0.0, 3.0)),
]
# Doorways in route order: (name, (x0, z0), (x1, z1)) of the opening's two jambs.
MAZE_DOORWAYS = [
    ("south rooms, x = 0", (0.0, -2.4), (0.0, -1.6)),
    ("south band -> middle band, z = -1", (2.2, -1.0), (3.0, -1.0)),
    ("middle rooms, x = 0", (0.0, -0.4), (0.0, 0.4)),
    ("middle band -> north band, z = +1", (-3.0, 1.0), (-2.2, 1.0)),
    ("north rooms, x = 0", (0.0, 1.6), (0.0, 2.4)),
]

CLUTTER_COUNT = 100_000
CLUTTER_SEED = 20240601
FLOOR_HALF = 20.0
CLUTTER_HALF = 2.0
CLUTTER_Z_MIN = 0.65  # |z| of every clutter vertex; the corridor is |z| < 0.6
CLUTTER_TOP = 0.3

# Each scene: its start, goal, bounds, clearance and a reference route (a polyline the checks
# walk to show a point keeping the clearance can get from start to goal).
SCENES = {
    "plate_hole": dict(
        start=(-1.2, 0.0, 0.0), goal=(1.2, 0.0, 0.0),
        bounds=((-2.0, -1.0, -1.0), (2.0, 1.0, 1.0)), clearance=0.1,
        route=[(-1.2, 0.0, 0.0), (1.2, 0.0, 0.0)]),
    # The plate_hole variants of the narrow-passage targets: the same plate, start, goal
    # and clearance, another ball (or the hole closed).
    "plate_hole_fits": dict(
        start=(-1.2, 0.0, 0.0), goal=(1.2, 0.0, 0.0),
        bounds=((-2.0, -1.0, -1.0), (2.0, 1.0, 1.0)), clearance=0.1,
        route=[(-1.2, 0.0, 0.0), (1.2, 0.0, 0.0)]),
    "plate_hole_squeeze": dict(
        start=(-1.2, 0.0, 0.0), goal=(1.2, 0.0, 0.0),
        bounds=((-2.0, -1.0, -1.0), (2.0, 1.0, 1.0)), clearance=0.1,
        route=[(-1.2, 0.0, 0.0), (1.2, 0.0, 0.0)]),
    "plate_hole_too_big": dict(
        start=(-1.2, 0.0, 0.0), goal=(1.2, 0.0, 0.0),
        bounds=((-2.0, -1.0, -1.0), (2.0, 1.0, 1.0)), clearance=0.1,
        route=[(-1.2, 0.0, 0.0), (1.2, 0.0, 0.0)]),
    "plate_hole_sealed": dict(
        start=(-1.2, 0.0, 0.0), goal=(1.2, 0.0, 0.0),
        bounds=((-2.0, -1.0, -1.0), (2.0, 1.0, 1.0)), clearance=0.1,
        route=[]),
    "bug_trap": dict(
        start=(-0.3, -0.3, 0.3), goal=(1.4, 0.0, 0.0),
        bounds=((-1.0, -1.0, -1.0), (1.8, 1.0, 1.0)), clearance=0.1,
        route=[(-0.3, -0.3, 0.3), (0.0, 0.0, 0.0), (1.4, 0.0, 0.0)]),
    "office_maze": dict(
        start=(-1.5, 0.5, -2.0), goal=(1.5, 0.5, 2.0),
        bounds=((-3.0, 0.24, -3.0), (3.0, 0.76, 3.0)), clearance=0.3,
        route=[(-1.5, 0.5, -2.0), (0.0, 0.5, -2.0), (2.6, 0.5, -2.0), (2.6, 0.5, -1.0),
               (2.6, 0.5, 0.0), (0.0, 0.5, 0.0), (-2.6, 0.5, 0.0), (-2.6, 0.5, 1.0),
               (-2.6, 0.5, 2.0), (0.0, 0.5, 2.0), (1.5, 0.5, 2.0)]),
    "clutter_floor": dict(
        start=(-1.8, 0.36, 0.0), goal=(1.8, 0.36, 0.0),
        bounds=((-2.2, 0.1, -0.6), (2.2, 1.0, 0.6)), clearance=0.1,
        route=[(-1.8, 0.36, 0.0), (1.8, 0.36, 0.0)]),
}


class CheckError(Exception):
    pass


def require(condition, message):
    if not condition:
        raise CheckError(message)


# --- small vector helpers ---------------------------------------------------------------------

def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def normalized(a):
    n = norm(a)
    return (0.0, 0.0, 0.0) if n == 0.0 else scale(a, 1.0 / n)


def tri_normal(t):
    return normalized(cross(sub(t[1], t[0]), sub(t[2], t[0])))


def tri_area(t):
    return 0.5 * norm(cross(sub(t[1], t[0]), sub(t[2], t[0])))


def f32(v):
    return struct.unpack("<f", struct.pack("<f", v))[0]


def f32v(p):
    return (f32(p[0]), f32(p[1]), f32(p[2]))


def fmt(v):
    """A coordinate as text: at most 6 decimals, no trailing zeros, never `-0`."""
    s = "%.6f" % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def fmt_vec(p):
    return "[" + ", ".join(fmt(c) if "." in fmt(c) else fmt(c) + ".0" for c in p) + "]"


def closest_point_on_triangle(p, a, b, c):
    """Ericson, Real-Time Collision Detection, 5.1.5."""
    ab, ac, ap = sub(b, a), sub(c, a), sub(p, a)
    d1, d2 = dot(ab, ap), dot(ac, ap)
    if d1 <= 0.0 and d2 <= 0.0:
        return a
    bp = sub(p, b)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    if d3 >= 0.0 and d4 <= d3:
        return b
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        denom = d1 - d3
        return add(a, scale(ab, d1 / denom)) if denom != 0.0 else a
    cp = sub(p, c)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    if d6 >= 0.0 and d5 <= d6:
        return c
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        denom = d2 - d6
        return add(a, scale(ac, d2 / denom)) if denom != 0.0 else a
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        denom = (d4 - d3) + (d5 - d6)
        return add(b, scale(sub(c, b), (d4 - d3) / denom)) if denom != 0.0 else b
    denom = va + vb + vc
    if denom == 0.0:  # zero-area triangle: nearest of its three edges
        best = None
        for u, v in ((a, b), (b, c), (c, a)):
            e = sub(v, u)
            ee = dot(e, e)
            t = 0.0 if ee == 0.0 else max(0.0, min(1.0, dot(sub(p, u), e) / ee))
            q = add(u, scale(e, t))
            if best is None or norm(sub(p, q)) < norm(sub(p, best)):
                best = q
        return best
    v = vb / denom
    w = vc / denom
    return add(a, add(scale(ab, v), scale(ac, w)))


class TriangleSet:
    """Triangles with their bounding boxes, for distance queries by brute force."""

    def __init__(self, tris):
        self.tris = tris
        self.boxes = [(tuple(min(t[k][i] for k in range(3)) for i in range(3)),
                       tuple(max(t[k][i] for k in range(3)) for i in range(3))) for t in tris]

    def distance(self, p):
        best = float("inf")
        for t, (lo, hi) in zip(self.tris, self.boxes):
            dx = max(lo[0] - p[0], 0.0, p[0] - hi[0])
            dy = max(lo[1] - p[1], 0.0, p[1] - hi[1])
            dz = max(lo[2] - p[2], 0.0, p[2] - hi[2])
            if dx * dx + dy * dy + dz * dz >= best * best:
                continue
            best = min(best, norm(sub(p, closest_point_on_triangle(p, *t))))
        return best


def route_samples(route, step=0.02):
    out = [route[0]]
    for a, b in zip(route, route[1:]):
        n = max(1, int(math.ceil(norm(sub(b, a)) / step)))
        out.extend(add(a, scale(sub(b, a), k / n)) for k in range(1, n + 1))
    return out


def segment_hits_triangle(p0, p1, t):
    """Moller-Trumbore on the segment p0-p1; returns the smallest barycentric margin or None."""
    d = sub(p1, p0)
    e1, e2 = sub(t[1], t[0]), sub(t[2], t[0])
    h = cross(d, e2)
    a = dot(e1, h)
    if abs(a) < 1e-15:
        return None
    f = 1.0 / a
    s = sub(p0, t[0])
    u = f * dot(s, h)
    q = cross(s, e1)
    v = f * dot(d, q)
    w = f * dot(e2, q)
    if u < 0.0 or v < 0.0 or u + v > 1.0 or w < 0.0 or w > 1.0:
        return None
    return min(u, v, 1.0 - u - v)


# --- writers ------------------------------------------------------------------------------------

def write_bytes(path, data):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)


def write_text(path, text):
    write_bytes(path, text.encode("ascii"))


def stl_header(text):
    raw = text.encode("ascii")
    require(len(raw) <= 80 and not raw.startswith(b"solid"), "bad STL header " + text)
    return raw.ljust(80, b" ")


def binary_stl(tris, header):
    out = [stl_header(header), struct.pack("<I", len(tris))]
    for t in tris:
        t32 = tuple(f32v(p) for p in t)
        n = tri_normal(t32)
        out.append(struct.pack("<12fH", *n, *t32[0], *t32[1], *t32[2], 0))
    return b"".join(out)


def ascii_stl(tris, name):
    lines = ["solid " + name]
    for t in tris:
        n = tri_normal(t)
        lines.append("  facet normal %s %s %s" % tuple(fmt(c) for c in n))
        lines.append("    outer loop")
        for p in t:
            lines.append("      vertex %s %s %s" % tuple(fmt(c) for c in p))
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid " + name)
    return "\n".join(lines) + "\n"


def obj_soup(tris, comments, obj_name):
    lines = ["# " + c if c else "#" for c in comments]
    lines.append("o " + obj_name)
    for t in tris:
        for p in t:
            lines.append("v %s %s %s" % tuple(fmt(c) for c in p))
    for i in range(len(tris)):
        lines.append("f %d %d %d" % (3 * i + 1, 3 * i + 2, 3 * i + 3))
    return "\n".join(lines) + "\n"


def collada(name, positions, faces, comments, meter=1.0, unit_name="meter", up_axis="Y_UP"):
    """Hand-written COLLADA 1.4.1: one geometry (positions + triangles), one node, one scene."""
    flat = " ".join(fmt(c) for p in positions for c in p)
    p_text = " ".join(str(i) for f in faces for i in f)
    gid = name + "-mesh"
    lines = [
        '<?xml version="1.0" encoding="utf-8"?>',
        '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">',
    ]
    lines += ["  <!-- %s -->" % c for c in comments]
    lines += [
        "  <asset>",
        "    <contributor>",
        "      <authoring_tool>softplan %s</authoring_tool>" % GENERATOR,
        "    </contributor>",
        # Required by the 1.4.1 schema; a fixed date keeps the output reproducible.
        "    <created>2000-01-01T00:00:00Z</created>",
        "    <modified>2000-01-01T00:00:00Z</modified>",
        '    <unit name="%s" meter="%s"/>' % (unit_name, fmt(meter)),
        "    <up_axis>%s</up_axis>" % up_axis,
        "  </asset>",
        "  <library_geometries>",
        '    <geometry id="%s" name="%s">' % (gid, name),
        "      <mesh>",
        '        <source id="%s-positions">' % gid,
        '          <float_array id="%s-positions-array" count="%d">%s</float_array>'
        % (gid, 3 * len(positions), flat),
        "          <technique_common>",
        '            <accessor source="#%s-positions-array" count="%d" stride="3">'
        % (gid, len(positions)),
        '              <param name="X" type="float"/>',
        '              <param name="Y" type="float"/>',
        '              <param name="Z" type="float"/>',
        "            </accessor>",
        "          </technique_common>",
        "        </source>",
        '        <vertices id="%s-vertices">' % gid,
        '          <input semantic="POSITION" source="#%s-positions"/>' % gid,
        "        </vertices>",
        '        <triangles count="%d">' % len(faces),
        '          <input semantic="VERTEX" source="#%s-vertices" offset="0"/>' % gid,
        "          <p>%s</p>" % p_text,
        "        </triangles>",
        "      </mesh>",
        "    </geometry>",
        "  </library_geometries>",
        "  <library_visual_scenes>",
        '    <visual_scene id="Scene" name="Scene">',
        '      <node id="%s" name="%s" type="NODE">' % (name, name),
        '        <matrix sid="transform">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>',
        '        <instance_geometry url="#%s" name="%s"/>' % (gid, name),
        "      </node>",
        "    </visual_scene>",
        "  </library_visual_scenes>",
        "  <scene>",
        '    <instance_visual_scene url="#Scene"/>',
        "  </scene>",
        "</COLLADA>",
    ]
    return "\n".join(lines) + "\n"


def soup_indices(tris):
    positions = [p for t in tris for p in t]
    faces = [(3 * i, 3 * i + 1, 3 * i + 2) for i in range(len(tris))]
    return positions, faces


# --- the meshes ---------------------------------------------------------------------------------

def plate_front():
    """The plate's front side (normal +x): grid cells minus the hole, then the zero-area ones."""
    tris = []
    for j in range(len(PLATE_Z) - 1):
        for i in range(len(PLATE_Y) - 1):
            y0, y1, z0, z1 = PLATE_Y[i], PLATE_Y[i + 1], PLATE_Z[j], PLATE_Z[j + 1]
            if abs(y0 + y1) < 1e-9 and abs(z0 + z1) < 1e-9:
                continue  # the hole
            p00, p10, p11, p01 = (0.0, y0, z0), (0.0, y1, z0), (0.0, y1, z1), (0.0, y0, z1)
            tris.append((p00, p10, p11))
            tris.append((p00, p11, p01))
    # Exporters leave slivers where they stitched the hole: insert them mid-list, not at the end.
    tris.insert(40, PLATE_ZERO_AREA[0])
    tris.insert(50, PLATE_ZERO_AREA[1])
    return tris


def plate_triangles():
    front = plate_front()
    back = [(t[0], t[2], t[1]) for t in front]
    return front + back


def trap_solid(cx, cy, cz):
    """Whether the bug-trap cell with centre (cx, cy, cz) is solid."""
    inner = abs(cx) < 0.7 and abs(cy) < 0.7 and abs(cz) < 0.7
    hole = 0.7 < cx < 0.8 and abs(cy) < 0.2 and abs(cz) < 0.2
    tube = (0.3 < cx < 0.7 and abs(cy) < 0.3 and abs(cz) < 0.3
            and not (abs(cy) < 0.2 and abs(cz) < 0.2))
    return (not inner and not hole) or tube


def trap_triangles():
    xs, ys, zs = TRAP_X, TRAP_YZ, TRAP_YZ
    axes = (xs, ys, zs)
    dims = (len(xs) - 1, len(ys) - 1, len(zs) - 1)

    def solid(idx):
        if any(i < 0 or i >= d for i, d in zip(idx, dims)):
            return False
        c = [0.5 * (axes[a][idx[a]] + axes[a][idx[a] + 1]) for a in range(3)]
        return trap_solid(*c)

    tris = []
    for i in range(dims[0]):
        for j in range(dims[1]):
            for k in range(dims[2]):
                idx = (i, j, k)
                if not solid(idx):
                    continue
                for axis in range(3):
                    for side in (-1, 1):
                        nb = list(idx)
                        nb[axis] += side
                        if solid(tuple(nb)):
                            continue
                        # The face at the cell's `side` end along `axis`, outward normal
                        # side * e_axis.
                        u, v = (axis + 1) % 3, (axis + 2) % 3
                        w = axes[axis][idx[axis] + (1 if side > 0 else 0)]
                        u0, u1 = axes[u][idx[u]], axes[u][idx[u] + 1]
                        v0, v1 = axes[v][idx[v]], axes[v][idx[v] + 1]

                        def pt(uu, vv):
                            p = [0.0, 0.0, 0.0]
                            p[axis], p[u], p[v] = w, uu, vv
                            return tuple(p)

                        # e_u x e_v = e_axis: (u0,v0) (u1,v0) (u1,v1) turns counter-clockwise
                        # about +axis.
                        q = [pt(u0, v0), pt(u1, v0), pt(u1, v1), pt(u0, v1)]
                        if side < 0:
                            q.reverse()
                        tris.append((q[0], q[1], q[2]))
                        tris.append((q[0], q[2], q[3]))
    return tris


def maze_triangles():
    tris = []
    for _name, (x0, z0), (x1, z1) in MAZE_WALLS:
        length = math.hypot(x1 - x0, z1 - z0)
        n = max(1, int(round(length / MAZE_COLUMN)))
        cols = [(round(x0 + (x1 - x0) * k / n, 9), round(z0 + (z1 - z0) * k / n, 9))
                for k in range(n + 1)]
        rows = [round(MAZE_HEIGHT * r / MAZE_ROWS, 9) for r in range(MAZE_ROWS + 1)]
        for r in range(MAZE_ROWS):
            for c in range(n):
                (ax, az), (bx, bz) = cols[c], cols[c + 1]
                p00, p10 = (ax, rows[r], az), (bx, rows[r], bz)
                p11, p01 = (bx, rows[r + 1], bz), (ax, rows[r + 1], az)
                tris.append((p00, p10, p11))
                tris.append((p00, p11, p01))
        # A zero-area triangle on the wall's top edge: three collinear points.
        (ax, az), (bx, bz), (cx, cz) = cols[0], cols[1], cols[2] if n >= 2 else cols[1]
        if n < 2:
            bx, bz = 0.5 * (ax + cx), 0.5 * (az + cz)
        tris.append(((ax, MAZE_HEIGHT, az), (bx, MAZE_HEIGHT, bz), (cx, MAZE_HEIGHT, cz)))
    return tris


def random_unit(rng):
    while True:
        p = (2.0 * rng.random() - 1.0, 2.0 * rng.random() - 1.0, 2.0 * rng.random() - 1.0)
        r2 = dot(p, p)
        if 1e-4 < r2 <= 1.0:
            return scale(p, 1.0 / math.sqrt(r2))


def random_dir2(rng):
    while True:
        x, y = 2.0 * rng.random() - 1.0, 2.0 * rng.random() - 1.0
        r2 = x * x + y * y
        if 1e-4 < r2 <= 1.0:
            s = 1.0 / math.sqrt(r2)
            return x * s, y * s


def clutter_triangles():
    f = FLOOR_HALF
    floor = [((-f, 0.0, -f), (-f, 0.0, f), (f, 0.0, f)),
             ((-f, 0.0, -f), (f, 0.0, f), (f, 0.0, -f))]
    rng = random.Random(CLUTTER_SEED)
    tris = []
    while len(tris) < CLUTTER_COUNT:
        centre = (rng.uniform(-CLUTTER_HALF + 0.02, CLUTTER_HALF - 0.02),
                  rng.uniform(0.02, CLUTTER_TOP - 0.02),
                  (1.0 if rng.random() < 0.5 else -1.0)
                  * rng.uniform(CLUTTER_Z_MIN + 0.02, CLUTTER_HALF - 0.02))
        n = random_unit(rng)
        helper = (1.0, 0.0, 0.0) if abs(n[0]) < 0.9 else (0.0, 1.0, 0.0)
        u = normalized(cross(helper, n))
        v = cross(n, u)
        a, b = rng.uniform(0.01, 0.03), rng.uniform(0.01, 0.03)
        d1, d2 = random_dir2(rng), random_dir2(rng)
        q1 = (a * d1[0], a * d1[1])
        q2 = (b * d2[0], b * d2[1])
        c = math.hypot(q2[0] - q1[0], q2[1] - q1[1])
        sin_angle = abs(q1[0] * q2[1] - q1[1] * q2[0]) / (a * b)
        if not (0.01 <= c <= 0.03 and sin_angle >= 0.3):
            continue
        g = ((q1[0] + q2[0]) / 3.0, (q1[1] + q2[1]) / 3.0)
        pts = []
        for q in ((0.0, 0.0), q1, q2):
            s, t = q[0] - g[0], q[1] - g[1]
            pts.append(f32v(add(centre, add(scale(u, s), scale(v, t)))))
        ok = all(0.0 < p[1] <= CLUTTER_TOP and abs(p[0]) <= CLUTTER_HALF
                 and CLUTTER_Z_MIN <= abs(p[2]) <= CLUTTER_HALF for p in pts)
        edges = [norm(sub(pts[(k + 1) % 3], pts[k])) for k in range(3)]
        if ok and all(0.0099 <= e <= 0.0301 for e in edges):
            tris.append(tuple(pts))
    return floor + tris


CUBE_VERTICES = [(-0.5, -0.5, -0.5), (0.5, -0.5, -0.5), (0.5, 0.5, -0.5), (-0.5, 0.5, -0.5),
                 (-0.5, -0.5, 0.5), (0.5, -0.5, 0.5), (0.5, 0.5, 0.5), (-0.5, 0.5, 0.5)]
_CUBE_QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (3, 7, 6, 2), (0, 4, 7, 3), (1, 2, 6, 5)]
CUBE_FACES = [f for a, b, c, d in _CUBE_QUADS for f in ((a, b, c), (a, c, d))]


def cube_tris(vertices=CUBE_VERTICES, faces=CUBE_FACES):
    return [tuple(vertices[i] for i in f) for f in faces]


def cube_files():
    v, fc = CUBE_VERTICES, CUBE_FACES
    about = ("unit cube, side 1 m, centred at the origin, 12 triangles wound counter-clockwise "
             "seen from outside; generated by %s" % GENERATOR)
    files = {}
    obj = ["# " + about, "o cube"]
    obj += ["v %s %s %s" % tuple(fmt(c) for c in p) for p in v]
    obj += ["f %d %d %d" % (a + 1, b + 1, c + 1) for a, b, c in fc]
    files["cube.obj"] = ("\n".join(obj) + "\n").encode("ascii")
    files["cube_ascii.stl"] = ascii_stl(cube_tris(), "cube").encode("ascii")
    files["cube_binary.stl"] = binary_stl(cube_tris(), "softplan unit cube, 12 triangles, "
                                          "metres, +y up (binary STL)")
    ply = ["ply", "format ascii 1.0", "comment " + about, "element vertex 8",
           "property float x", "property float y", "property float z", "element face 12",
           "property list uchar int vertex_indices", "end_header"]
    ply += ["%s %s %s" % tuple(fmt(c) for c in p) for p in v]
    ply += ["3 %d %d %d" % f for f in fc]
    files["cube.ply"] = ("\n".join(ply) + "\n").encode("ascii")
    off = ["OFF", "# " + about, "8 12 0"]
    off += ["%s %s %s" % tuple(fmt(c) for c in p) for p in v]
    off += ["3 %d %d %d" % f for f in fc]
    files["cube.off"] = ("\n".join(off) + "\n").encode("ascii")
    files["cube.dae"] = collada("cube", v, fc, [about]).encode("ascii")
    # Z-up, centimetres: the inverse of (x, y, z)_zup -> (x, z, -y)_yup, times 100.
    zup = [(100.0 * x, -100.0 * z, 100.0 * y) for x, y, z in v]
    files["cube_cm_zup.dae"] = collada(
        "cube", zup, fc,
        [about.replace("generated", "given in centimetres with Z up (an importer that honours "
                       "<unit> and <up_axis> yields cube.dae exactly); generated")],
        meter=0.01, unit_name="centimeter", up_axis="Z_UP").encode("ascii")
    files["cube.gltf"], files["cube.glb"] = gltf_cube()
    return files


def gltf_cube():
    positions = b"".join(struct.pack("<3f", *p) for p in CUBE_VERTICES)
    indices = b"".join(struct.pack("<3H", *f) for f in CUBE_FACES)
    blob = positions + indices  # 96 + 72 = 168 bytes, both views 4-byte aligned

    def document(uri):
        buffer = {"byteLength": len(blob)}
        if uri is not None:
            buffer = {"uri": uri, "byteLength": len(blob)}
        return {
            "asset": {"version": "2.0", "generator": "softplan " + GENERATOR},
            "scene": 0,
            "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0, "name": "cube"}],
            "meshes": [{"name": "cube",
                        "primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
            "accessors": [
                {"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
                 "min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5]},
                {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"},
            ],
            "bufferViews": [
                {"buffer": 0, "byteOffset": 0, "byteLength": len(positions), "target": 34962},
                {"buffer": 0, "byteOffset": len(positions), "byteLength": len(indices),
                 "target": 34963},
            ],
            "buffers": [buffer],
        }

    uri = "data:application/octet-stream;base64," + base64.b64encode(blob).decode("ascii")
    gltf = (json.dumps(document(uri), indent=2) + "\n").encode("ascii")
    js = json.dumps(document(None), separators=(",", ":")).encode("ascii")
    js += b" " * (-len(js) % 4)
    bin_chunk = blob + b"\0" * (-len(blob) % 4)
    total = 12 + 8 + len(js) + 8 + len(bin_chunk)
    glb = (struct.pack("<III", 0x46546C67, 2, total) + struct.pack("<II", len(js), 0x4E4F534A) + js
           + struct.pack("<II", len(bin_chunk), 0x004E4942) + bin_chunk)
    return gltf, glb


# --- scenes -------------------------------------------------------------------------------------

BODY = """body:
  mesh: {type: icosphere, level: 3, radius: 0.25}   # 642 nodes, rest diameter 0.5 m
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0
"""

SIMULATION = """simulation:
  # 0.8*sqrt((0.5/642)/500) = 1.0e-3 s is the stability limit; keep a factor of two.
  dt: 5.0e-4
  max_time: %s
"""

CONSTRAINTS = """constraints:
  max_spring_strain: 0.5
  min_volume_ratio: 0.5
"""


def body_text(radius, note):
    return BODY.replace("radius: 0.25}   # 642 nodes, rest diameter 0.5 m",
                        "radius: %s}   # 642 nodes, %s" % (fmt(radius), note))


def scene_text(name, header, obstacles, gravity, planner_extra, max_time, body=BODY):
    s = SCENES[name]
    lo, hi = s["bounds"]
    head = ["# %s: %s" % (name, header[0])] + ["# " + line if line else "#" for line in header[1:]]
    head += ["#", "# Generated by %s -- do not edit by hand: change the script and" % GENERATOR,
             "# run it again."]
    parts = ["\n".join(head) + "\n", "softplan: 1\n",
             "world:\n  bounds: {min: %s, max: %s}\n  gravity: %s\n"
             % (fmt_vec(lo), fmt_vec(hi), fmt_vec(gravity)),
             "obstacles:\n" + obstacles, body,
             "task:\n  start: %s\n  goal: %s\n  goal_tolerance: 0.1\n"
             % (fmt_vec(s["start"]), fmt_vec(s["goal"])),
             "planner:\n  type: prm\n  clearance: %s\n%s" % (fmt(s["clearance"]), planner_extra),
             "follower:\n  type: hybrid\n  speed: 0.5\n",
             SIMULATION % max_time, CONSTRAINTS]
    return "\n".join(parts)


def mesh_obstacle(name, path, comment):
    return ("  # %s\n  - {type: mesh, name: %s, path: %s,\n"
            "     translation: [0.0, 0.0, 0.0], rotation_deg: [0, 0, 0], scale: 1.0}\n"
            % (comment, name, path))


def scene_files():
    files = {}
    files["plate_hole.yaml"] = scene_text(
        "plate_hole",
        ["a thin plate (a zero-thickness sheet, x = 0, y and z in [-1.2, 1.2]) spans the",
         "world; its only opening is a square hole |y| < 0.18, |z| < 0.18 (0.36 m across) centred",
         "on the x axis. The ball's rest diameter is 0.50 m, so it must squeeze through (flatten",
         "by ~28%) to get from start to goal. The plate comes from a COLLADA file exported",
         "double-sided as a triangle soup (meshes/plate_hole.dae: 180 triangles, two of them",
         "zero-area). The mesh counterpart of narrow_gap.yaml. No gravity."],
        mesh_obstacle("plate", "meshes/plate_hole.dae",
                      "reaches past the bounds (|y|, |z| <= 1): the hole is the only way through"),
        (0.0, 0.0, 0.0),
        "  # the hole leaves the point robot |y|, |z| <= 0.08 with 0.1 m clearance\n", "20.0")
    plate = mesh_obstacle("plate", "meshes/plate_hole.dae",
                          "reaches past the bounds (|y|, |z| <= 1): the hole is the only way through")
    files["plate_hole_fits.yaml"] = scene_text(
        "plate_hole_fits",
        ["plate_hole.yaml with a ball that fits the hole: rest diameter 0.30 m against the",
         "0.36 m square hole. The first narrow-passage target: 20 of 20 seeds reach the",
         "goal (the straight start-goal segment is itself valid for the point robot)."],
        plate, (0.0, 0.0, 0.0), "", "20.0",
        body_text(0.15, "rest diameter 0.30 m (the hole: 0.36 m)"))
    files["plate_hole_squeeze.yaml"] = scene_text(
        "plate_hole_squeeze",
        ["plate_hole.yaml with a ball 20% larger than the hole: rest diameter 0.432 m",
         "against the 0.36 m square hole, so it must flatten to pass. The target: 20 of",
         "20 seeds reach the goal on the native backend."],
        plate, (0.0, 0.0, 0.0), "", "20.0",
        body_text(0.216, "rest diameter 0.432 m = 1.2 x the 0.36 m hole"))
    files["plate_hole_too_big.yaml"] = scene_text(
        "plate_hole_too_big",
        ["plate_hole.yaml with a ball far too big for the hole: rest diameter 0.90 m, 2.5",
         "times the 0.36 m hole, which is the only way through. Every attempt at the hole",
         "breaks a material limit or stalls; after planner.passage_attempts failures there the",
         "hole is sealed and the run ends no_safe_path (exit 3), never goal-not-reached."],
        plate, (0.0, 0.0, 0.0), "", "60.0",
        body_text(0.45, "rest diameter 0.90 m = 2.5 x the 0.36 m hole"))
    files["plate_hole_sealed.yaml"] = scene_text(
        "plate_hole_sealed",
        ["plate_hole.yaml with its hole closed by a lid",
         "(a box 4 cm thick over the hole): no route joins start and goal, for any body. The",
         "planner grows its roadmap to planner.max_milestones and the run ends roadmap_budget",
         "(exit 7) within seconds."],
        plate + "  # the lid over the hole\n"
        "  - {type: box, name: lid, center: [0.0, 0.0, 0.0], half_extents: [0.02, 0.25, 0.25]}\n",
        (0.0, 0.0, 0.0), "", "20.0")
    files["bug_trap.yaml"] = scene_text(
        "bug_trap",
        ["the ball starts inside a closed cubic room (outer [-0.8, 0.8]^3, walls 0.1 m,",
         "inner [-0.7, 0.7]^3) whose only exit is a tunnel through the +x wall: inner section",
         "|y| < 0.2, |z| < 0.2 (0.4 m, narrower than the 0.50 m ball), from its mouth inside the",
         "room at x = 0.3 (a tube |y|, |z| < 0.3 standing 0.4 m into the room) to the outside",
         "face at x = 0.8. The goal is outside, 0.6 m beyond the exit. The room is one closed,",
         "outward-wound binary STL solid (meshes/bug_trap.stl, a triangle soup). No gravity."],
        mesh_obstacle("bug_trap", "meshes/bug_trap.stl", "the room with its exit tunnel"),
        (0.0, 0.0, 0.0),
        "  initial_milestones: 3000   # the tunnel is a narrow passage\n"
        "  max_milestones: 20000\n", "30.0")
    files["office_maze.yaml"] = scene_text(
        "office_maze",
        ["an office floor plan, x and z in [-3, 3], of zero-thickness walls 1 m high",
         "(y from 0 to 1; meshes/office_maze.obj, an OBJ triangle soup of 612 triangles, 12 of",
         "them zero-area). Walls at z = -1 (x from -3 to 2.2) and z = +1 (x from -2.2 to 3) make",
         "three 2 m bands, each split at x = 0 into two rooms; 0.8 m doorways: x = 0 at z in",
         "[-2.4, -1.6], [-0.4, 0.4] and [1.6, 2.4]; z = -1 at x in [2.2, 3]; z = +1 at x in",
         "[-3, -2.2]. The ball (radius 0.25) floats at mid-height y = 0.5 from the south-west",
         "room to the north-east one along a serpentine route of about 17.4 m; the bounds keep",
         "its centroid in y in [0.24, 0.76] (the whole ball must fit inside the bounds at its",
         "start), well below the 1.1 m the point robot would need to pass over a wall. No",
         "gravity and no floor."],
        mesh_obstacle("office_maze", "meshes/office_maze.obj", "walls only, no floor"),
        (0.0, 0.0, 0.0),
        "  # the ball's radius + 5 cm keeps it off the sheet walls; a 0.8 m doorway leaves the\n"
        "  # point robot a 0.2 m band\n"
        "  initial_milestones: 2000\n  max_milestones: 20000\n", "80.0")
    files["clutter_floor.yaml"] = scene_text(
        "clutter_floor",
        ["a mixed-size triangle mesh (meshes/clutter_floor.stl, binary STL): a 40 m x 40 m",
         "floor at y = 0 made of 2 huge triangles, and 100 000 small ones (edges 1-3 cm, random",
         "orientation) scattered over x in [-2, 2], 0.65 <= |z| <= 2, 0 < y <= 0.3. A clear",
         "corridor |z| < 0.6 runs along x; the bounds keep the planner in it. Under gravity the",
         "ball drops 0.11 m onto the floor and is pushed along the corridor across the patch.",
         "Start and goal sit 0.36 m up, the ball's radius plus the clearance, and the bounds",
         "reach down to y = 0.1 because the whole ball must fit inside them at its start."],
        mesh_obstacle("clutter_floor", "meshes/clutter_floor.stl",
                      "2 floor triangles + 100 000 clutter triangles"),
        (0.0, -9.81, 0.0), "  shortcut: true   # a straight run down the corridor\n", "20.0")
    return {k: v.encode("ascii") for k, v in files.items()}


def mesh_files():
    plate = plate_triangles()
    pos, faces = soup_indices(plate)
    plate_comment = ("plate with a square hole: a zero-thickness sheet at x = 0, |y|, |z| <= 1.2, "
                     "hole |y|, |z| < 0.18; triangle soup, double-sided (90 faces, then the same "
                     "90 reversed); two faces are zero-area; generated by %s" % GENERATOR)
    maze_notes = [
        "office_maze: zero-thickness walls 1 m high (y 0..1) on x, z in [-3, 3], no floor.",
        "Triangle soup: every face has its own three vertices. 600 wall triangles and 12",
        "zero-area ones (three collinear points on each wall's top edge).",
        "Generated by %s -- do not edit by hand." % GENERATOR,
        "",
    ]
    return {
        "meshes/plate_hole.dae": collada("plate", pos, faces, [plate_comment]).encode("ascii"),
        "meshes/bug_trap.stl": binary_stl(
            trap_triangles(), "softplan bug_trap: hollow room with exit tunnel, metres, +y up"),
        "meshes/office_maze.obj": obj_soup(maze_triangles(), maze_notes, "office_maze")
        .encode("ascii"),
        "meshes/clutter_floor.stl": binary_stl(
            clutter_triangles(), "softplan clutter_floor: 2 floor + 100000 clutter triangles, "
            "metres, +y up"),
    }


# --- readers (for the checks) -------------------------------------------------------------------

def read_binary_stl(path):
    data = path.read_bytes()
    require(len(data) >= 84, "%s: shorter than an STL header" % path)
    require(not data.startswith(b"solid"), "%s: binary STL header starts with `solid`" % path)
    (count,) = struct.unpack_from("<I", data, 80)
    require(len(data) == 84 + 50 * count, "%s: size %d != 84 + 50*%d" % (path, len(data), count))
    tris, normals = [], []
    for i in range(count):
        r = struct.unpack_from("<12fH", data, 84 + 50 * i)
        require(r[12] == 0, "%s: attribute bytes not zero" % path)
        normals.append(r[0:3])
        tris.append((r[3:6], r[6:9], r[9:12]))
    return tris, normals


def read_ascii_stl(path):
    tris, cur = [], []
    for line in path.read_text().splitlines():
        w = line.split()
        if w and w[0] == "vertex":
            cur.append(tuple(float(c) for c in w[1:4]))
            if len(cur) == 3:
                tris.append(tuple(cur))
                cur = []
    return tris


def read_obj(path):
    v, faces = [], []
    for line in path.read_text().splitlines():
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            v.append(tuple(float(c) for c in w[1:4]))
        elif w[0] == "f":
            faces.append(tuple(int(c.split("/")[0]) - 1 for c in w[1:]))
    return v, faces


def read_dae(path):
    ns = {"c": "http://www.collada.org/2005/11/COLLADASchema"}
    root = ET.parse(path).getroot()
    require(root.get("version") == "1.4.1", "%s: not COLLADA 1.4.1" % path)
    unit = float(root.find("c:asset/c:unit", ns).get("meter"))
    up = root.find("c:asset/c:up_axis", ns).text.strip()
    geoms = root.findall("c:library_geometries/c:geometry", ns)
    require(len(geoms) == 1, "%s: expected one geometry" % path)
    arr = geoms[0].find("c:mesh/c:source/c:float_array", ns)
    flat = [float(c) for c in arr.text.split()]
    require(len(flat) == int(arr.get("count")), "%s: float_array count" % path)
    v = [tuple(flat[i:i + 3]) for i in range(0, len(flat), 3)]
    tri = geoms[0].find("c:mesh/c:triangles", ns)
    p = [int(c) for c in tri.find("c:p", ns).text.split()]
    require(len(p) == 3 * int(tri.get("count")), "%s: <p> length != 3 * count" % path)
    node = root.find("c:library_visual_scenes/c:visual_scene/c:node", ns)
    matrix = [float(c) for c in node.find("c:matrix", ns).text.split()]
    require(matrix == [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "%s: matrix" % path)
    require(node.find("c:instance_geometry", ns).get("url") == "#" + geoms[0].get("id"),
            "%s: node does not instance the geometry" % path)
    require(root.find("c:scene/c:instance_visual_scene", ns) is not None, "%s: no scene" % path)
    return v, [tuple(p[i:i + 3]) for i in range(0, len(p), 3)], unit, up


def read_ply(path):
    lines = path.read_text().splitlines()
    require(lines[0] == "ply" and lines[1] == "format ascii 1.0", "%s: header" % path)
    end = lines.index("end_header")
    nv = nf = None
    for line in lines[:end]:
        w = line.split()
        if w[:2] == ["element", "vertex"]:
            nv = int(w[2])
        if w[:2] == ["element", "face"]:
            nf = int(w[2])
    body = lines[end + 1:]
    v = [tuple(float(c) for c in body[i].split()) for i in range(nv)]
    faces = []
    for line in body[nv:nv + nf]:
        w = [int(c) for c in line.split()]
        require(w[0] == len(w) - 1, "%s: face list length" % path)
        faces.append(tuple(w[1:]))
    return v, faces


def read_off(path):
    lines = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    require(lines[0] == "OFF", "%s: header" % path)
    nv, nf, _ = (int(c) for c in lines[1].split())
    v = [tuple(float(c) for c in lines[2 + i].split()) for i in range(nv)]
    faces = [tuple(int(c) for c in lines[2 + nv + i].split()[1:]) for i in range(nf)]
    return v, faces


def gltf_mesh(doc, blob):
    prim = doc["meshes"][0]["primitives"][0]
    pa = doc["accessors"][prim["attributes"]["POSITION"]]
    ia = doc["accessors"][prim["indices"]]
    require(pa["componentType"] == 5126 and pa["type"] == "VEC3", "glTF POSITION type")
    require(ia["componentType"] == 5123 and ia["type"] == "SCALAR", "glTF indices type")
    pv, iv = doc["bufferViews"][pa["bufferView"]], doc["bufferViews"][ia["bufferView"]]
    v = [struct.unpack_from("<3f", blob, pv["byteOffset"] + 12 * i) for i in range(pa["count"])]
    idx = struct.unpack_from("<%dH" % ia["count"], blob, iv["byteOffset"])
    for k in range(3):
        require(pa["min"][k] == min(p[k] for p in v) and pa["max"][k] == max(p[k] for p in v),
                "glTF POSITION min/max")
    return v, [tuple(idx[i:i + 3]) for i in range(0, len(idx), 3)]


def read_gltf(path):
    doc = json.loads(path.read_text())
    uri = doc["buffers"][0]["uri"]
    prefix = "data:application/octet-stream;base64,"
    require(uri.startswith(prefix), "%s: buffer is not embedded" % path)
    blob = base64.b64decode(uri[len(prefix):])
    require(len(blob) == doc["buffers"][0]["byteLength"], "%s: byteLength" % path)
    return gltf_mesh(doc, blob)


def read_glb(path):
    data = path.read_bytes()
    magic, version, length = struct.unpack_from("<III", data, 0)
    require(magic == 0x46546C67 and version == 2 and length == len(data), "%s: header" % path)
    jlen, jtype = struct.unpack_from("<II", data, 12)
    require(jtype == 0x4E4F534A and jlen % 4 == 0, "%s: JSON chunk" % path)
    doc = json.loads(data[20:20 + jlen])
    blen, btype = struct.unpack_from("<II", data, 20 + jlen)
    require(btype == 0x004E4942 and blen % 4 == 0, "%s: BIN chunk" % path)
    blob = data[28 + jlen:28 + jlen + blen]
    require(20 + jlen + 8 + blen == len(data), "%s: chunk lengths" % path)
    require("uri" not in doc["buffers"][0], "%s: GLB buffer has a uri" % path)
    return gltf_mesh(doc, blob)


# --- checks -------------------------------------------------------------------------------------

def weld(tris):
    index, verts, faces = {}, [], []
    for t in tris:
        f = []
        for p in t:
            if p not in index:
                index[p] = len(verts)
                verts.append(p)
            f.append(index[p])
        faces.append(tuple(f))
    return verts, faces


def check_closed_manifold(verts, faces, what):
    """Every undirected edge in exactly 2 faces, in opposite directions; every vertex one fan;
    one component; Euler characteristic 2; positive volume. Returns the volume."""
    directed = {}
    for fi, f in enumerate(faces):
        require(len(set(f)) == 3, "%s: face %d repeats a vertex" % (what, fi))
        for k in range(3):
            e = (f[k], f[(k + 1) % 3])
            require(e not in directed, "%s: directed edge %s used twice (bad winding or "
                    "non-manifold)" % (what, e))
            directed[e] = fi
    for (a, b) in directed:
        require((b, a) in directed, "%s: edge (%d, %d) has one face (open)" % (what, a, b))
    edges = len(directed) // 2
    # One fan per vertex: walk the faces around each vertex through the directed edges.
    around = {}
    for f in faces:
        for k in range(3):
            around.setdefault(f[k], []).append((f[(k + 1) % 3], f[(k + 2) % 3]))
    for v, ring in around.items():
        nxt = dict(ring)
        require(len(nxt) == len(ring), "%s: vertex %d is not a single fan" % (what, v))
        start = ring[0][0]
        cur, steps = start, 0
        while True:
            cur = nxt[cur]
            steps += 1
            if cur == start:
                break
        require(steps == len(ring),
                "%s: vertex %d is not a single fan (%d of its %d faces in the first)"
                % (what, v, steps, len(ring)))
    parent = list(range(len(faces)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for (a, b), fi in directed.items():
        ra, rb = find(fi), find(directed[(b, a)])
        if ra != rb:
            parent[ra] = rb
    comps = len({find(i) for i in range(len(faces))})
    require(comps == 1, "%s: %d connected components" % (what, comps))
    euler = len(verts) - edges + len(faces)
    require(euler == 2, "%s: Euler characteristic %d, expected 2" % (what, euler))
    vol = sum(dot(verts[a], cross(verts[b], verts[c])) for a, b, c in faces) / 6.0
    require(vol > 0.0, "%s: signed volume %g is not positive (inward winding)" % (what, vol))
    return vol


def bounds_of(tris):
    pts = [p for t in tris for p in t]
    return (tuple(min(p[i] for p in pts) for i in range(3)),
            tuple(max(p[i] for p in pts) for i in range(3)))


def close(a, b, tol=1e-6):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


def canonical(t):
    """The triangle's vertices rotated so the smallest comes first (keeps the winding)."""
    k = min(range(3), key=lambda i: t[i])
    return (t[k], t[(k + 1) % 3], t[(k + 2) % 3])


def check_route(name, tset, log, walk=True):
    """Start, goal and the whole ball at its start inside the bounds; start and goal at least the
    ball's radius + the clearance from the mesh (as tests/scene/scene_loader_test.cpp,
    StartAndGoalLeaveRoomForTheBody, asks); with `walk`, the reference route keeps the clearance."""
    s = SCENES[name]
    lo, hi = s["bounds"]
    for key in ("start", "goal"):
        p = s[key]
        require(all(lo[i] <= p[i] <= hi[i] for i in range(3)),
                "%s: %s outside the bounds" % (name, key))
    require(all(lo[i] < s["start"][i] - BALL_RADIUS and s["start"][i] + BALL_RADIUS < hi[i]
                for i in range(3)), "%s: the ball at its start does not fit the bounds" % name)
    d_start, d_goal = tset.distance(s["start"]), tset.distance(s["goal"])
    require(min(d_start, d_goal) >= s["clearance"] + BALL_RADIUS,
            "%s: start/goal closer to the mesh than the ball's radius + the clearance" % name)
    text = "  %s: start %.3f m and goal %.3f m from the mesh" % (name, d_start, d_goal)
    if walk:
        worst = min(tset.distance(p) for p in route_samples(s["route"]))
        require(worst >= s["clearance"],
                "%s: the reference route comes within %.3f m of the mesh" % (name, worst))
        text += "; the reference route keeps >= %.3f m" % worst
    log(text + " (clearance %.2f, ball radius %.2f)" % (s["clearance"], BALL_RADIUS))


def check_plate(path, log):
    v, faces, unit, up = read_dae(path)
    require(unit == 1.0 and up == "Y_UP", "plate: unit/up axis")
    require(len(v) == 3 * len(faces) and sorted(i for f in faces for i in f) == list(range(len(v))),
            "plate: not a soup (a vertex is shared or unused)")
    tris = [tuple(v[i] for i in f) for f in faces]
    require(len(tris) == 180, "plate: %d triangles, expected 180" % len(tris))
    lo, hi = bounds_of(tris)
    require(close(lo, (0, -1.2, -1.2)) and close(hi, (0, 1.2, 1.2)), "plate: bounds %s %s"
            % (lo, hi))
    zero = [t for t in tris if tri_area(t) == 0.0]
    require(len(zero) == 4, "plate: %d zero-area faces, expected 2 x 2" % len(zero))
    from collections import Counter
    count = Counter(canonical(t) for t in tris)
    for t, n in count.items():
        r = canonical((t[0], t[2], t[1]))
        require(count[r] == n, "plate: face %s has no reversed twin" % (t,))
    front = [t for t in tris if tri_normal(t)[0] > 0.5]
    back = [t for t in tris if tri_normal(t)[0] < -0.5]
    require(len(front) == len(back) == 88, "plate: %d front / %d back faces" % (len(front),
                                                                                len(back)))
    area = sum(tri_area(t) for t in front)
    require(abs(area - (2.4 ** 2 - 0.36 ** 2)) < 1e-9, "plate: area %g" % area)
    for t in tris:  # nothing inside the hole
        tlo, thi = bounds_of([t])
        require(not (tlo[1] < HOLE_HALF - 1e-9 and thi[1] > -HOLE_HALF + 1e-9 and
                     tlo[2] < HOLE_HALF - 1e-9 and thi[2] > -HOLE_HALF + 1e-9 and tri_area(t) > 0),
                "plate: a face covers the hole")
    log("%s: COLLADA, %d triangles (88 + 2 zero-area, each twice with opposite windings), "
        "%d unshared vertices, one-side area %.4f m^2, hole 0.36 x 0.36 m clear"
        % (path, len(tris), len(v), area))
    check_route("plate_hole", TriangleSet(tris), log)


def check_bug_trap(path, log):
    tris, normals = read_binary_stl(path)
    for t, n in zip(tris, normals):
        require(close(n, tri_normal(t)), "bug_trap: stored normal disagrees with the winding")
    verts, faces = weld(tris)
    vol = check_closed_manifold(verts, faces, "bug_trap")
    require(abs(vol - TRAP_VOLUME) < 1e-5, "bug_trap: volume %g, expected %g" % (vol, TRAP_VOLUME))
    lo, hi = bounds_of(tris)
    require(close(lo, (-0.8,) * 3) and close(hi, (0.8,) * 3), "bug_trap: bounds")
    # The field's inside test: ray parity along (0.5773, 0.5774, 0.5775) from start and goal.
    d = normalized((0.5773, 0.5774, 0.5775))
    for key in ("start", "goal"):
        p = SCENES["bug_trap"][key]
        hits = [segment_hits_triangle(p, add(p, scale(d, 10.0)), t) for t in tris]
        hits = [h for h in hits if h is not None]
        require(len(hits) % 2 == 0, "bug_trap: %s is inside the solid by ray parity" % key)
        require(all(h > 1e-6 for h in hits), "bug_trap: %s's parity ray grazes an edge" % key)
    log("%s: binary STL, %d triangles; welded: %d vertices, %d edges, closed 2-manifold, "
        "outward, one component, Euler 2, volume %.6f m^3 (expected %.6f)"
        % (path, len(tris), len(verts), len(faces) * 3 // 2, vol, TRAP_VOLUME))
    check_route("bug_trap", TriangleSet(tris), log)


def segment_crosses_walls(tris, a, b, y=0.5):
    p0, p1 = (a[0], y, a[1]), (b[0], y, b[1])
    return any(segment_hits_triangle(p0, p1, t) is not None for t in tris if tri_area(t) > 0)


def check_maze(path, log):
    v, faces = read_obj(path)
    require(len(v) == 3 * len(faces) and sorted(i for f in faces for i in f) == list(range(len(v))),
            "maze: not a soup")
    tris = [tuple(v[i] for i in f) for f in faces]
    require(len(tris) == 612, "maze: %d triangles, expected 612" % len(tris))
    zero = [t for t in tris if tri_area(t) == 0.0]
    require(len(zero) == 12, "maze: %d zero-area faces, expected 12" % len(zero))
    lo, hi = bounds_of(tris)
    require(close(lo, (-3, 0, -3)) and close(hi, (3, 1, 3)), "maze: bounds %s %s" % (lo, hi))
    length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for _, a, b in MAZE_WALLS)
    area = sum(tri_area(t) for t in tris)
    require(abs(area - length * MAZE_HEIGHT) < 1e-6, "maze: wall area %g" % area)
    for name, a, b in MAZE_DOORWAYS:
        width = math.hypot(b[0] - a[0], b[1] - a[1])
        require(width >= 0.7, "maze: doorway %s only %.2f m" % (name, width))
        # The doorway line, shrunk by 1 mm at each jamb, crosses no wall.
        e = ((b[0] - a[0]) / width * 0.001, (b[1] - a[1]) / width * 0.001)
        require(not segment_crosses_walls(tris, (a[0] + e[0], a[1] + e[1]),
                                          (b[0] - e[0], b[1] - e[1])),
                "maze: doorway %s is blocked" % name)
    s = SCENES["office_maze"]
    require(segment_crosses_walls(tris, (s["start"][0], s["start"][2]),
                                  (s["goal"][0], s["goal"][2])),
            "maze: the straight line from start to goal is open")
    log("%s: OBJ soup, %d triangles (600 + 12 zero-area), %d vertices, %.1f m of walls, "
        "5 doorways 0.8 m wide open, straight start-goal line blocked"
        % (path, len(tris), len(v), length))
    check_route("office_maze", TriangleSet(tris), log)


def check_clutter(path, log):
    tris, normals = read_binary_stl(path)
    require(len(tris) == 2 + CLUTTER_COUNT, "clutter: %d triangles" % len(tris))
    for t, n in zip(tris[:2], normals[:2]):
        require(n == (0.0, 1.0, 0.0) and tri_normal(t) == (0.0, 1.0, 0.0), "clutter: floor normal")
    require(abs(sum(tri_area(t) for t in tris[:2]) - 1600.0) < 1e-6, "clutter: floor area")
    emin, emax, amin = float("inf"), 0.0, float("inf")
    for t in tris[2:]:
        for k in range(3):
            e = norm(sub(t[(k + 1) % 3], t[k]))
            emin, emax = min(emin, e), max(emax, e)
        amin = min(amin, tri_area(t))
    lo, hi = bounds_of(tris[2:])
    zmin = min(abs(p[2]) for t in tris[2:] for p in t)
    require(0.0099 <= emin and emax <= 0.0301, "clutter: edges %g..%g" % (emin, emax))
    require(lo[0] >= -2.0 and hi[0] <= 2.0 and lo[2] >= -2.0 and hi[2] <= 2.0 and lo[1] > 0.0
            and hi[1] <= 0.3 and zmin >= CLUTTER_Z_MIN, "clutter: out of its patch")
    log("%s: binary STL, %d triangles (2 floor, 40 x 40 m; %d clutter: edges %.4f..%.4f m, "
        "min area %.2e m^2, x %.3f..%.3f, y %.4f..%.4f, |z| >= %.4f), %d bytes"
        % (path, len(tris), CLUTTER_COUNT, emin, emax, amin, lo[0], hi[0], lo[1], hi[1], zmin,
           path.stat().st_size))
    s = SCENES["clutter_floor"]
    # The corridor, without walking 100 000 triangles: the route runs along z = 0 at a constant
    # height; the clutter is >= zmin away in z, the floor the route's height below.
    to_clutter = zmin - max(abs(p[2]) for p in s["route"])
    to_floor = min(p[1] for p in s["route"])
    require(to_clutter >= s["clearance"] + BALL_RADIUS, "clutter: route too close to the clutter")
    require(to_floor >= s["clearance"] + BALL_RADIUS, "clutter: route too close to the floor")
    log("  clutter_floor: the route keeps %.3f m from the clutter and %.3f m from the floor"
        % (to_clutter, to_floor))
    check_route("clutter_floor", TriangleSet(tris), log, walk=False)


def check_cubes(fixtures, log):
    ref = cube_tris()
    ref_set = {canonical(t) for t in ref}
    vol = check_closed_manifold(CUBE_VERTICES, CUBE_FACES, "cube")
    require(abs(vol - 1.0) < 1e-12, "cube: volume %g" % vol)
    for name in ("cube.obj", "cube.ply", "cube.off", "cube.dae", "cube_cm_zup.dae", "cube.gltf",
                 "cube.glb", "cube_ascii.stl", "cube_binary.stl"):
        path = fixtures / name
        if name.endswith(".stl"):
            tris = read_binary_stl(path)[0] if "binary" in name else read_ascii_stl(path)
            verts, faces = weld(tris)
        else:
            if name.endswith(".obj"):
                verts, faces = read_obj(path)
            elif name.endswith(".ply"):
                verts, faces = read_ply(path)
            elif name.endswith(".off"):
                verts, faces = read_off(path)
            elif name.endswith(".dae"):
                verts, faces, unit, up = read_dae(path)
                if name == "cube_cm_zup.dae":
                    require(unit == 0.01 and up == "Z_UP", "%s: unit/up" % name)
                    require(all(abs(c) == 50.0 for p in verts for c in p), "%s: not +-50" % name)
                    verts = [(x * unit, z * unit, -y * unit) for x, y, z in verts]
                else:
                    require(unit == 1.0 and up == "Y_UP", "%s: unit/up" % name)
            elif name.endswith(".gltf"):
                verts, faces = read_gltf(path)
            else:
                verts, faces = read_glb(path)
            require(len(verts) == 8, "%s: %d vertices, expected 8 shared" % (name, len(verts)))
            require([tuple(p) for p in verts] == CUBE_VERTICES and faces == CUBE_FACES,
                    "%s: not the reference vertices and faces" % name)
        tris = [tuple(tuple(verts[i]) for i in f) for f in faces]
        require(len(tris) == 12 and {canonical(t) for t in tris} == ref_set,
                "%s: not the reference cube" % name)
        check_closed_manifold(*weld(tris), name)
        log("%s: 12 triangles, %d vertices as stored, the reference cube (closed, outward, V = 1)"
            % (path, 36 if name.endswith(".stl") else 8))


def check_scenes(out_dir, log):
    for name in SCENES:
        text = (out_dir / (name + ".yaml")).read_text()
        require(text.startswith("# %s:" % name) and GENERATOR in text.split("softplan: 1")[0],
                "%s.yaml: header comment" % name)
        log("%s: %d lines" % (out_dir / (name + ".yaml"), text.count("\n")))


def check_all(out_dir, fixtures, log):
    check_plate(out_dir / "meshes/plate_hole.dae", log)
    check_bug_trap(out_dir / "meshes/bug_trap.stl", log)
    check_maze(out_dir / "meshes/office_maze.obj", log)
    check_clutter(out_dir / "meshes/clutter_floor.stl", log)
    check_cubes(fixtures, log)
    check_scenes(out_dir, log)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out-dir", type=Path, default=None,
                        help="where the scenes go, the meshes under its meshes/ "
                             "(default: the repository's scenes/)")
    parser.add_argument("--fixtures-dir", type=Path, default=None,
                        help="where the cube fixtures go (default: the repository's "
                             "tests/geometry/data/, or OUT_DIR/fixtures/ when --out-dir is given)")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; check the files already there")
    parser.add_argument("--quiet", action="store_true", help="print only failures")
    args = parser.parse_args(argv)
    out_dir = args.out_dir if args.out_dir is not None else REPO / "scenes"
    fixtures = args.fixtures_dir
    if fixtures is None:
        fixtures = REPO / "tests/geometry/data" if args.out_dir is None else out_dir / "fixtures"

    def log(message):
        if not args.quiet:
            print(message)

    if not args.check:
        for rel, data in sorted(mesh_files().items()):
            write_bytes(out_dir / rel, data)
        for rel, data in sorted(scene_files().items()):
            write_bytes(out_dir / rel, data)
        for rel, data in sorted(cube_files().items()):
            write_bytes(fixtures / rel, data)
    try:
        check_all(out_dir, fixtures, log)
    except (CheckError, OSError, ValueError, KeyError, ET.ParseError) as e:
        print("check failed: %s" % e, file=sys.stderr)
        return 1
    log("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
