#!/usr/bin/python3
"""Renders frames of a flexcond VTK series headless (VTK offscreen; run under xvfb-run where no
display exists): the chain at several times overlaid, coloured by the elastic displacement, and
one body close up with its deformation magnified, mesh edges drawn.

    xvfb-run -a /usr/bin/python3 scripts/render_vtk.py results/solid_link/chain.pvd out.png \
        [--times 0,0.5,1,1.5,2] [--body 0] [--scale 200]
"""
import argparse
import os
import xml.etree.ElementTree as ET

import vtk

p = argparse.ArgumentParser()
p.add_argument("pvd")
p.add_argument("png")
p.add_argument("--times", default="0,0.4,0.8,1.2,1.6,2.0")
p.add_argument("--body", type=int, default=0)
p.add_argument("--scale", type=float, default=200.0)
a = p.parse_args()

frames = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(a.pvd).getroot().iter("DataSet")]
base = os.path.dirname(a.pvd)


def read(file):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(base, file))
    r.Update()
    g = r.GetOutput()
    g.GetPointData().SetActiveVectors("elastic_displacement")
    return g


def nearest(t):
    return min(frames, key=lambda f: abs(f[0] - t))


lut = vtk.vtkLookupTable()
lut.SetHueRange(0.667, 0.0)
lut.Build()
window = vtk.vtkRenderWindow()
window.SetOffScreenRendering(1)
window.SetSize(1600, 700)
left, right = vtk.vtkRenderer(), vtk.vtkRenderer()
left.SetViewport(0, 0, 0.62, 1)
right.SetViewport(0.62, 0, 1, 1)
for r in (left, right):
    r.SetBackground(1, 1, 1)
    window.AddRenderer(r)

# Left: the chain at the times asked for, surfaces coloured by |elastic displacement|.
times = [float(t) for t in a.times.split(",")]
grids = [read(nearest(t)[1]) for t in times]
umax = max(g.GetPointData().GetArray("elastic_displacement").GetMaxNorm() for g in grids) or 1.0
for g in grids:
    surface = vtk.vtkDataSetSurfaceFilter()
    surface.SetInputData(g)
    norm = vtk.vtkArrayCalculator()
    norm.SetInputConnection(surface.GetOutputPort())
    norm.AddVectorArrayName("elastic_displacement")
    norm.SetFunction("mag(elastic_displacement)")
    norm.SetResultArrayName("u")
    tube = vtk.vtkPolyDataMapper()
    tube.SetInputConnection(norm.GetOutputPort())
    tube.SetScalarModeToUsePointFieldData()
    tube.SelectColorArray("u")
    tube.SetScalarRange(0, umax)
    tube.SetLookupTable(lut)
    actor = vtk.vtkActor()
    actor.SetMapper(tube)
    actor.GetProperty().SetLineWidth(3)
    actor.GetProperty().SetRepresentationToWireframe()
    left.AddActor(actor)
bar = vtk.vtkScalarBarActor()
bar.SetLookupTable(tube.GetLookupTable())
bar.SetTitle("|elastic displacement| [m]")
bar.GetTitleTextProperty().SetColor(0, 0, 0)
bar.GetLabelTextProperty().SetColor(0, 0, 0)
bar.SetNumberOfLabels(4)
bar.SetWidth(0.07)
bar.SetHeight(0.6)
bar.SetPosition(0.02, 0.1)
left.AddActor2D(bar)
text = vtk.vtkTextActor()
text.SetInput("ten solid links, t = " + ", ".join("%g" % nearest(t)[0] for t in times) + " s")
text.GetTextProperty().SetColor(0, 0, 0)
text.GetTextProperty().SetFontSize(22)
text.SetPosition(20, 660)
left.AddActor2D(text)
left.ResetCamera()
left.GetActiveCamera().Zoom(1.3)

# Right: one body of the last frame, deformation magnified, mesh edges.
last = grids[-1]
body = vtk.vtkThreshold()
body.SetInputData(last)
body.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_CELLS, "body")
body.SetLowerThreshold(a.body - 0.5)
body.SetUpperThreshold(a.body + 0.5)
warp = vtk.vtkWarpVector()
warp.SetInputConnection(body.GetOutputPort())
warp.SetScaleFactor(a.scale)
surf = vtk.vtkDataSetSurfaceFilter()
surf.SetInputConnection(warp.GetOutputPort())
surf.SetNonlinearSubdivisionLevel(1)
mag = vtk.vtkArrayCalculator()
mag.SetInputConnection(surf.GetOutputPort())
mag.AddVectorArrayName("elastic_displacement")
mag.SetFunction("mag(elastic_displacement)")
mag.SetResultArrayName("u")
mag.Update()
mapper = vtk.vtkDataSetMapper()
mapper.SetInputConnection(mag.GetOutputPort())
mapper.SetScalarModeToUsePointFieldData()
mapper.SelectColorArray("u")
mapper.SetLookupTable(lut)
mapper.SetScalarRange(mag.GetOutput().GetPointData().GetArray("u").GetRange())
actor = vtk.vtkActor()
actor.SetMapper(mapper)
actor.GetProperty().EdgeVisibilityOn()
actor.GetProperty().SetEdgeColor(0.2, 0.2, 0.2)
right.AddActor(actor)
label = vtk.vtkTextActor()
label.SetInput("link %d at t = %g s, deformation x %g" % (a.body + 1, nearest(times[-1])[0], a.scale))
label.GetTextProperty().SetColor(0, 0, 0)
label.GetTextProperty().SetFontSize(22)
label.SetPosition(20, 660)
right.AddActor2D(label)
right.ResetCamera()
cam = right.GetActiveCamera()
cam.Azimuth(30)
cam.Elevation(25)
right.ResetCamera()
cam.Zoom(1.2)

window.Render()
shot = vtk.vtkWindowToImageFilter()
shot.SetInput(window)
png = vtk.vtkPNGWriter()
png.SetFileName(a.png)
png.SetInputConnection(shot.GetOutputPort())
png.Write()
print("wrote", a.png)
