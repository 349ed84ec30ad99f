"""Snapshots of the forming benchmarks for doc/ (ParaView):

    xvfb-run -a pvbatch scripts/render_forming.py WORKDIR OUTDIR

renders the last output of each run directory of benchmarks/forming.sh:
the stretching bars coloured by temperature, the coining workpieces by the
equivalent plastic strain on one fixed scale, 0-5 (a few nodes at the
tool's edge reach 15-450; above 5 they show in the top colour), as points
(the particles at their current positions), and writes
OUTDIR/forming_<run>.png.
"""
import glob
import os
import sys

from paraview.simple import (ColorBy, CreateView, Delete,
                             GetColorTransferFunction, GetScalarBar, Render,
                             SaveScreenshot, Show,
                             XMLPartitionedUnstructuredGridReader)

work, out = sys.argv[1], sys.argv[2]
for d in sorted(glob.glob(os.path.join(work, "*"))):
    if not os.path.isdir(d):
        continue
    files = sorted(glob.glob(os.path.join(d, "solution_*.pvtu")))
    if not files:
        continue
    name = os.path.basename(d)
    field = "temperature" if name.startswith("stretching") else "plastic_strain"
    r = XMLPartitionedUnstructuredGridReader(FileName=[files[-1]])
    view = CreateView("RenderView")
    view.ViewSize = [420, 1000] if name.startswith("stretching") else [1200, 500]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.Background = [1, 1, 1]
    view.OrientationAxesVisibility = 0
    disp = Show(r, view)
    disp.SetRepresentationType("Points")
    disp.PointSize = 4
    ColorBy(disp, ("POINTS", field))
    disp.RescaleTransferFunctionToDataRange(True, False)
    disp.SetScalarBarVisibility(view, True)
    lut = GetColorTransferFunction(field)
    lut.ApplyPreset("Jet", True)
    if field == "plastic_strain":
        # one scale for ALE and TL at every resolution
        lut.RescaleTransferFunction(0.0, 5.0)
        lut.AutomaticRescaleRangeMode = "Never"
    bar = GetScalarBar(lut, view)
    bar.TitleColor = [0, 0, 0]
    bar.LabelColor = [0, 0, 0]
    bar.Title = field + " (" + name + ", t = %.3g s)" % r.TimestepValues[-1] \
        if r.TimestepValues else field + " (" + name + ")"
    bar.ComponentTitle = ""
    b = r.GetDataInformation().GetBounds()
    c = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
    size = max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
    view.CameraFocalPoint = c
    if name.startswith("stretching"):
        # along +y onto the x-z plane, the bar's axis vertical
        view.CameraPosition = [c[0], c[1] - 3 * size, c[2]]
        view.CameraViewUp = [0, 0, 1]
    else:
        # along -z onto the x-y plane
        view.CameraPosition = [c[0], c[1], c[2] + 3 * size]
        view.CameraViewUp = [0, 1, 0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.55 * (b[5] - b[4] if name.startswith("stretching") else b[1] - b[0]) * (1.0 if name.startswith("stretching") else 0.45)
    Render(view)
    png = os.path.join(out, "forming_%s.png" % name)
    SaveScreenshot(png, view, ImageResolution=view.ViewSize)
    print(png)
    Delete(disp)
    Delete(view)
    Delete(r)
