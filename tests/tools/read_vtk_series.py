#!/usr/bin/python3
"""Reads a flexcond VTK series with a real reader (meshio): the .pvd's frames, then the last
frame's points, cells and elastic displacement at the nodes asked for.

    read_vtk_series.py <series.pvd> <node index>...
"""
import os
import sys
import xml.etree.ElementTree as ET

import meshio

pvd = sys.argv[1]
frames = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
print("frames", len(frames))
for f in frames:
    print("frame", f.get("timestep"), f.get("file"))
last = meshio.read(os.path.join(os.path.dirname(pvd), frames[-1].get("file")))
print("points", len(last.points))
for block in last.cells:
    print("cells", block.type, len(block.data))
u = last.point_data["elastic_displacement"]
for arg in sys.argv[2:]:
    i = int(arg)
    print("node", i, *("%.17g" % v for v in last.points[i]), *("%.17g" % v for v in u[i]))
