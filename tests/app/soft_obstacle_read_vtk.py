"""Reads the soft obstacles' series of a `softplan export --format vtk` folder back with VTK's own
XML reader (python3-vtk9, through export_read_vtk.py) and prints, per obstacle, its collection's
comment and each frame's summary as JSON, for tests/app/soft_obstacle_outputs_test.cpp.

Usage: soft_obstacle_read_vtk.py EXPORT_DIR OBSTACLE_COUNT
"""

import json
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from export_read_vtk import frame_summary  # noqa: E402
from vtkmodules.vtkCommonCore import vtkOutputWindow  # noqa: E402


def main():
    folder = Path(sys.argv[1])
    out = []
    for k in range(int(sys.argv[2])):
        path = folder / f"soft_obstacle_{k}.pvd"
        text = path.read_text()
        comment = re.search(r"<!--(.*?)-->", text, re.S)
        collection = ET.fromstring(text)
        if collection.get("type") != "Collection":
            sys.exit(f"{path} is not a VTK Collection")
        frames = []
        for dataset in collection.iter("DataSet"):
            summary = frame_summary(folder / dataset.get("file"))
            summary["timestep"] = float(dataset.get("timestep"))
            frames.append(summary)
        out.append({"comment": comment.group(1).strip() if comment else "", "frames": frames})
    print(json.dumps(out))


if __name__ == "__main__":
    vtkOutputWindow.GetInstance().SetDisplayModeToAlwaysStdErr()
    main()
