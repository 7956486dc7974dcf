#!/usr/bin/env python3
"""Run the translated disk at 32^2 with graphics every 20 steps, then open
what ParaView opens (VTK's XML readers): solution.pvd and interface.pvd list
the same times; every solution-NNNN.vtu has the VOF fields; every
interface-NNNN.vtu has one line cell per PLIC segment, each inside the tank
and of length at most a cell diagonal, and the segments' count matches the
partially filled cells of the same step."""
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

harvester, scene = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp()
prm = os.path.join(work, "scene.prm")
with open(prm, "w") as f:
    f.write(f"include {scene}\n"
            "subsection Mesh\n  set Tank cells = 32, 32\nend\n"
            "subsection Time\n  set Output interval = 20\nend\n"
            "subsection Output\n  set Write graphics = true\n"
            f"  set Output directory = {work}/out\nend\n")
run = subprocess.run([harvester, prm], capture_output=True, text=True)
if run.returncode != 0:
    sys.exit("harvester failed:\n" + run.stdout + run.stderr)

folder = os.path.join(work, "out")
def records(name):
    root = ET.parse(os.path.join(folder, name)).getroot()
    return [(float(d.get("timestep")), d.get("file"))
            for d in root.findall(".//DataSet")]
solutions, interfaces = records("solution.pvd"), records("interface.pvd")
assert len(solutions) >= 3, solutions
assert [t for t, _ in solutions] == [t for t, _ in interfaces], \
    (solutions, interfaces)

h = 1.0 / 32
for (time, solution), (_, segments) in zip(solutions, interfaces):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(folder, solution))
    reader.Update()
    grid = reader.GetOutput()
    data = grid.GetPointData()
    names = {data.GetArrayName(i) for i in range(data.GetNumberOfArrays())}
    for name in ["volume_fraction", "curvature", "normal_x", "normal_y",
                 "surface_tension_force_x", "surface_tension_force_y"]:
        assert name in names, f"{solution}: {name} missing from {names}"
    assert grid.GetNumberOfCells() == 32 * 32
    # deal.II writes the cell data at the 4 vertices of each cell patch.
    f = vtk_to_numpy(data.GetArray("volume_fraction")).reshape(-1, 4)[:, 0]
    partial = int(((f > 0) & (f < 1)).sum())
    assert f.min() >= 0 and f.max() <= 1, (f.min(), f.max())

    lines = vtk.vtkXMLUnstructuredGridReader()
    lines.SetFileName(os.path.join(folder, segments))
    lines.Update()
    polyline = lines.GetOutput()
    n = polyline.GetNumberOfCells()
    assert n == partial, f"t = {time}: {n} segments, {partial} partial cells"
    points = vtk_to_numpy(polyline.GetPoints().GetData())
    assert abs(points[:, :2]).max() <= 0.5 + 1e-12
    for k in range(n):
        cell = polyline.GetCell(k)
        assert cell.GetCellType() == vtk.VTK_LINE
        a, b = points[2 * k], points[2 * k + 1]
        assert ((a - b) ** 2).sum() ** 0.5 <= 2 ** 0.5 * h * (1 + 1e-9)
    print(f"t = {time:.4f}: {solution} and {segments}, {n} segments: ok")
