#!/usr/bin/env python3
"""Writes the frame logs of tests/reliability/run_cases.txt (`softplan render` bad input).

Each folder holds one frames.bin in the format of render/include/softplan/render/frame_log.hpp:
"SPFRAMES", u32 version, u32 n + n bytes scene path, f64 fps, f64 strain limit, u32 #V, u32 #F,
#F x 3 u32 faces, then records (u8 tag, u32 payload bytes, payload). Run it from this folder to
make them again; the files are committed, so the tests do not need Python.
"""
import math
import os
import struct

# A tetrahedron: 4 nodes, 4 outward faces.
NODES = [(0.0, 0.5, 0.0), (0.2, 0.3, 0.0), (-0.1, 0.3, 0.2), (-0.1, 0.3, -0.2)]
FACES = [(0, 2, 1), (0, 3, 2), (0, 1, 3), (1, 2, 3)]
SCENE = b"/nonexistent/short_drop.yaml"  # always replaced by --scene in the cases


def header(fps=10.0, strain=0.5, nodes=len(NODES), faces=FACES, face_count=None, magic=b"SPFRAMES"):
    out = magic + struct.pack("<I", 1) + struct.pack("<I", len(SCENE)) + SCENE
    out += struct.pack("<ddI", fps, strain, nodes)
    out += struct.pack("<I", len(faces) if face_count is None else face_count)
    for f in faces:
        out += struct.pack("<3I", *f)
    return out


def frame(time):
    payload = struct.pack("<d", time)
    for x, y, z in NODES:
        payload += struct.pack("<3f", x, y, z)
    payload += struct.pack("<4f", 0.0, 0.0, 0.0, 0.0)
    return b"F" + struct.pack("<I", len(payload)) + payload


def write(folder, data):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "frames.bin"), "wb") as f:
        f.write(data)


# A good log of two frames (the camera cases replay it with a bad camera).
write("tetra", header() + frame(0.0) + frame(0.1))
# Not a frame log at all.
write("bad_magic", header(magic=b"NOTALOG!"))
# The header claims 4e9 faces (48 GB) and holds none: refused before anything is allocated.
write("huge_faces", header(faces=[], face_count=4_000_000_000))
# The header claims 4e9 nodes: more than any body.
write("huge_nodes", header(nodes=4_000_000_000, faces=[]))
# A frame rate that is not a number.
write("nan_fps", header(fps=math.nan) + frame(0.0))
# A strain limit of infinity (the strain colours would be meaningless).
write("inf_strain_limit", header(strain=math.inf) + frame(0.0))
# Cut inside the faces.
write("cut_header", header()[:-6])


def overlay(milestones, links, path, active=None):
    payload = struct.pack("<I", len(milestones))
    for p in milestones:
        payload += struct.pack("<3f", *p)
    for edges in (links, []):  # links, then removed links
        payload += struct.pack("<I", len(edges))
        for a, b in edges:
            payload += struct.pack("<2I", a, b)
    payload += struct.pack("<I", len(path))
    for p in path:
        payload += struct.pack("<3f", *p)
    payload += struct.pack("<B", 1 if active else 0) + struct.pack("<3f", *(active or (0, 0, 0)))
    return b"O" + struct.pack("<I", len(payload)) + payload


# A roadmap overlay with a NaN milestone, an infinite one and a NaN path point (`softplan view`
# leaves them out of run.glb with a notice, issue item 12).
write("nan_overlay", header() + overlay(
    [(0.0, 0.3, 0.0), (math.nan, 0.3, 0.0), (0.2, 0.3, 0.1), (math.inf, 0.0, 0.0)],
    [(0, 1), (0, 2), (2, 3)], [(0.0, 0.3, 0.0), (0.1, math.nan, 0.0), (0.2, 0.3, 0.1)],
    (0.0, 0.3, 0.0)) + frame(0.0) + frame(0.1))
