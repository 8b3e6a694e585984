"""A headless ParaView picture of a `softplan export --format vtk` folder: the body at one frame,
coloured by strain, over the obstacles. Run with ParaView's batch interpreter (Debian: apt-get
install paraview; not one of softplan's dependencies):

  xvfb-run -a pvbatch --force-offscreen-rendering scripts/paraview_screenshot.py \
      RUN_DIR/vtk OUT.png [TIME [ZOOM]]

TIME (simulated s) defaults to the last frame; ZOOM (default 1) narrows the view around the body.
The strain colours span the run's range over all frames. Debian's ParaView draws through X even
offscreen, hence xvfb-run (Debian: xvfb). Used for docs/images/paraview_export.png.
"""

import sys

from paraview.simple import (
    ColorBy, GetActiveViewOrCreate, GetAnimationScene, GetColorTransferFunction,
    GetScalarBar, OpenDataFile, SaveScreenshot, Show)


def main():
    folder, out = sys.argv[1], sys.argv[2]
    series = OpenDataFile(f"{folder}/run.pvd")
    obstacles = OpenDataFile(f"{folder}/obstacles.vtp")
    times = series.TimestepValues  # a list, or one number for a series of one frame
    times = list(times) if hasattr(times, "__len__") else [times]
    time = float(sys.argv[3]) if len(sys.argv) > 3 else times[-1]
    zoom = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0

    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [800, 450]
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0

    shown = Show(obstacles, view)
    ColorBy(shown, None)
    shown.DiffuseColor = [0.72, 0.74, 0.78]
    shown.Opacity = 0.45

    body = Show(series, view)
    body.SetRepresentationType("Surface With Edges")
    body.EdgeColor = [0.15, 0.15, 0.2]
    ColorBy(body, ("POINTS", "strain"))
    strain = GetColorTransferFunction("strain")
    strain.ApplyPreset("Viridis (matplotlib)", True)
    body.RescaleTransferFunctionToDataRangeOverTime()
    bar = GetScalarBar(strain, view)
    bar.Title = "strain"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    body.SetScalarBarVisibility(view, True)

    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.AnimationTime = time
    view.ViewTime = time

    # From the front left and above, the scenes' y up; everything in view, then closer.
    view.CameraPosition = [-1.4, 0.7, 1.0]
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera(False)
    view.GetActiveCamera().Zoom(zoom)
    SaveScreenshot(out, view, ImageResolution=[800, 450], CompressionLevel="9")


main()
