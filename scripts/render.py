"""Render the last output time of an alesph run to a PNG, the particles
colored by one field (ours, not from the paper). A ParaView batch script:

    xvfb-run -a pvbatch scripts/render.py RUN_DIR FIELD OUT.png [WIDTH HEIGHT]

RUN_DIR is an output directory (G - Output/Directory) with solution.xdmf
(G - Output/Format = hdf5) or solution.pvd (vtu); if it has both, the one
written last is used. FIELD is a point field of the output (displacement,
velocity, pressure, von_mises_stress, J, particle_id, and with the
formulations that have them temperature, plastic_strain, J_Psi,
material_displacement); a vector is colored by its magnitude. Needs
Debian's paraview (pvbatch) and, without a display, xvfb (xvfb-run)."""
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, PVDReader,
                             Render, ResetCamera, SaveScreenshot, Show,
                             XDMFReader)


def series_file(run_dir):
    """solution.xdmf or solution.pvd of @p run_dir, the newer if both."""
    found = [os.path.join(run_dir, name)
             for name in ('solution.xdmf', 'solution.pvd')
             if os.path.isfile(os.path.join(run_dir, name))]
    if not found:
        sys.exit('render.py: %s has neither solution.xdmf nor solution.pvd'
                 % run_dir)
    return max(found, key=os.path.getmtime)


def main():
    if len(sys.argv) not in (4, 6):
        sys.exit('usage: pvbatch render.py RUN_DIR FIELD OUT.png '
                 '[WIDTH HEIGHT]')
    run_dir, field, out = sys.argv[1:4]
    size = [int(x) for x in sys.argv[4:6]] or [1024, 768]
    series = series_file(run_dir)
    if series.endswith('.xdmf'):
        reader = XDMFReader(FileNames=[series])
    else:
        reader = PVDReader(FileName=series)
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues or [])
    last = times[-1] if times else 0.0
    reader.UpdatePipeline(last)
    fields = reader.PointData.keys()
    if field not in fields:
        sys.exit('render.py: no point field %s in %s; it has: %s'
                 % (field, series, ', '.join(fields)))

    view = GetActiveViewOrCreate('RenderView')
    view.ViewSize = size
    view.ViewTime = last
    view.OrientationAxesVisibility = 1
    display = Show(reader, view)
    display.SetRepresentationType('Points')
    display.PointSize = 4
    display.RenderPointsAsSpheres = 1
    components = reader.PointData[field].GetNumberOfComponents()
    if components > 1:
        ColorBy(display, ('POINTS', field, 'Magnitude'))
    else:
        ColorBy(display, ('POINTS', field))
    display.RescaleTransferFunctionToDataRange(True, False)
    display.SetScalarBarVisibility(view, True)
    view.CameraPosition = [1, -1.5, 1]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 0, 1]
    ResetCamera(view)
    Render(view)
    SaveScreenshot(out, view, ImageResolution=size)
    print('render.py: %s at t = %.9g s (%d of %d times), colored by %s -> %s'
          % (os.path.basename(series), last, len(times), len(times), field,
             out))


main()
