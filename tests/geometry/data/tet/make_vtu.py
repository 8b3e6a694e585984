#!/usr/bin/python3
"""Writes the .vtu and VTK 5.1 test files from gmsh_ball.msh with meshio (python3-meshio).

meshio writes ASCII and inline base64 ("binary") VTU, zlib-compressed VTU and VTK 5.1 legacy
files; its VTU writer has no appended mode, so the appended files lay meshio's own arrays out
the way VTK's writer does (each array: a UInt32 byte count, then the data; raw or base64).
Run from this folder: /usr/bin/python3 make_vtu.py
"""
import base64
import struct

import meshio
import numpy

ball = meshio.read("gmsh_ball.msh")
tets = meshio.Mesh(ball.points, [("tetra", ball.cells_dict["tetra"])])
meshio.write("meshio_ball_ascii.vtu", tets, binary=False)
meshio.write("meshio_ball_binary.vtu", tets, binary=True, compression=None)
meshio.write("meshio_ball_zlib.vtu", tets, binary=True, compression="zlib")
meshio.write("meshio_ball.vtk", tets, binary=True)


def appended(path, encoding):
    cells = tets.cells_dict["tetra"].astype(numpy.int64)
    arrays = [
        ("Points", "Float64", 3, tets.points.astype(numpy.float64)),
        ("connectivity", "Int64", 1, cells.reshape(-1)),
        ("offsets", "Int64", 1, numpy.arange(4, 4 * len(cells) + 1, 4, dtype=numpy.int64)),
        ("types", "UInt8", 1, numpy.full(len(cells), 10, dtype=numpy.uint8)),
    ]
    blobs, tags, offset = [], [], 0
    for name, kind, components, data in arrays:
        raw = data.tobytes()
        header = struct.pack("<I", len(raw))
        blob = header + raw if encoding == "raw" else (
            base64.b64encode(header) + base64.b64encode(raw))
        tags.append(f'<DataArray type="{kind}" Name="{name}" NumberOfComponents="{components}" '
                    f'format="appended" offset="{offset}"/>')
        blobs.append(blob)
        offset += len(blob)
    text = ('<?xml version="1.0"?>\n'
            '<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian" '
            'header_type="UInt32">\n<UnstructuredGrid>\n'
            f'<Piece NumberOfPoints="{len(tets.points)}" NumberOfCells="{len(cells)}">\n'
            f'<Points>\n{tags[0]}\n</Points>\n<Cells>\n{tags[1]}\n{tags[2]}\n{tags[3]}\n'
            '</Cells>\n</Piece>\n</UnstructuredGrid>\n'
            f'<AppendedData encoding="{encoding}">\n_')
    with open(path, "wb") as out:
        out.write(text.encode() + b"".join(blobs) + b"\n</AppendedData>\n</VTKFile>\n")


appended("ball_appended_raw.vtu", "raw")
appended("ball_appended_base64.vtu", "base64")
