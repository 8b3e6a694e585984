#!/usr/bin/python3
"""Writes the VTK-written test files from meshio_ball_ascii.vtu with VTK 9's own writers
(python3-vtk9): XML appended (raw and base64, no compressor, UInt64 headers for one of them) and
legacy binary (VTK 5.1 offsets/connectivity). Run from this folder: /usr/bin/python3 make_vtk9.py
"""
import vtk

reader = vtk.vtkXMLUnstructuredGridReader()
reader.SetFileName("meshio_ball_ascii.vtu")
reader.Update()
grid = reader.GetOutput()

for name, encode, header in (("vtk9_ball_appended_raw.vtu", False, "UInt32"),
                             ("vtk9_ball_appended_base64.vtu", True, "UInt64"),
                             ("vtk9_ball_binary.vtu", None, "UInt32")):
    writer = vtk.vtkXMLUnstructuredGridWriter()
    writer.SetFileName(name)
    writer.SetInputData(grid)
    writer.SetCompressorTypeToNone()
    if header == "UInt64":
        writer.SetHeaderTypeToUInt64()
    if encode is None:
        writer.SetDataModeToBinary()
    else:
        writer.SetDataModeToAppended()
        writer.SetEncodeAppendedData(encode)
    writer.Write()

legacy = vtk.vtkUnstructuredGridWriter()
legacy.SetFileName("vtk9_ball_bin.vtk")
legacy.SetInputData(grid)
legacy.SetFileTypeToBinary()
legacy.Write()
