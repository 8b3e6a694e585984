"""Reads a `softplan export --format vtk` folder back with VTK's own XML readers (Debian's
python3-vtk9) and prints what they found as JSON, for tests/app/export_cli_test.cpp to compare with
the frame log. The collection (.pvd) is parsed as XML: vtkPVDReader is ParaView's, not VTK's.

Usage: export_read_vtk.py EXPORT_DIR
"""

import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkOutputWindow
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


class ReaderErrors:
    """Fails on any error or warning the reader reports (VTK otherwise only prints them)."""

    def __init__(self):
        self.messages = []

    def __call__(self, caller, event):
        self.messages.append(f"{event} from {caller.GetClassName()}")


def read_polydata(path):
    reader = vtkXMLPolyDataReader()
    errors = ReaderErrors()
    reader.AddObserver("ErrorEvent", errors)
    reader.AddObserver("WarningEvent", errors)
    reader.SetFileName(str(path))
    reader.Update()
    if errors.messages or reader.GetErrorCode() != 0:
        sys.exit(f"{path}: VTK's reader failed: {errors.messages}")
    return reader.GetOutput()


def polys_are_triangles(data):
    cells = data.GetPolys()
    offsets = vtk_to_numpy(cells.GetOffsetsArray())
    return bool(((offsets[1:] - offsets[:-1]) == 3).all())


def frame_summary(path):
    data = read_polydata(path)
    points = vtk_to_numpy(data.GetPoints().GetData())
    strain = vtk_to_numpy(data.GetPointData().GetArray("strain"))
    velocity = vtk_to_numpy(data.GetPointData().GetArray("velocity"))
    time = vtk_to_numpy(data.GetFieldData().GetArray("TimeValue"))
    connectivity = vtk_to_numpy(data.GetPolys().GetConnectivityArray())
    return {
        "points": int(data.GetNumberOfPoints()),
        "triangles": int(data.GetNumberOfPolys()),
        "all_triangles": polys_are_triangles(data),
        "max_index": int(connectivity.max()),
        "strain_min": float(strain.min()),
        "strain_max": float(strain.max()),
        "strain_tuples": int(strain.shape[0]),
        "velocity_shape": list(velocity.shape),
        "node0_position": [float(x) for x in points[0]],
        "node0_velocity": [float(x) for x in velocity[0]],
        "time_value": float(time[0]),
    }


def main():
    folder = Path(sys.argv[1])
    collection = ET.parse(folder / "run.pvd").getroot()
    if collection.get("type") != "Collection":
        sys.exit("run.pvd is not a VTK Collection")
    frames = []
    for dataset in collection.iter("DataSet"):
        summary = frame_summary(folder / dataset.get("file"))
        summary["timestep"] = float(dataset.get("timestep"))
        frames.append(summary)
    obstacles = read_polydata(folder / "obstacles.vtp")
    owner = vtk_to_numpy(obstacles.GetCellData().GetArray("obstacle"))
    print(json.dumps({
        "frames": frames,
        "obstacle_triangles": int(obstacles.GetNumberOfPolys()),
        "obstacle_all_triangles": polys_are_triangles(obstacles),
        "obstacle_ids": sorted({int(i) for i in owner}),
        "obstacle_bounds": list(obstacles.GetBounds()),
    }))


if __name__ == "__main__":
    vtkOutputWindow.GetInstance().SetDisplayModeToAlwaysStdErr()
    main()
