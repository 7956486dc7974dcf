#!/usr/bin/env python3
"""Run a small magnet-pair scene, then open its solution.pvd the way ParaView
does (VTK's own XML readers) and check the fields a user looks at: the names
psi, H, B, M, M1, H1, B_magnitude, chi, material_id, the number of cells, and B at
points of the field line against field_line.csv (VTK's probe filter
interpolates the written Q2 patches linearly; the tolerance says so)."""
import csv
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

harvester, prm = sys.argv[1], sys.argv[2]
run = subprocess.run([harvester, prm], capture_output=True, text=True)
if run.returncode != 0:
    sys.exit("harvester failed:\n" + run.stdout + run.stderr)

folder = "results/vtu_readback"
pvd = ET.parse(os.path.join(folder, "solution.pvd")).getroot()
datasets = pvd.findall(".//DataSet")
assert len(datasets) == 1, "solution.pvd should list one data set"
vtu = os.path.join(folder, datasets[0].get("file"))

reader = vtk.vtkXMLUnstructuredGridReader()
reader.SetFileName(vtu)
reader.Update()
grid = reader.GetOutput()
point_arrays = {grid.GetPointData().GetArrayName(i)
                for i in range(grid.GetPointData().GetNumberOfArrays())}
cell_arrays = {grid.GetCellData().GetArrayName(i)
               for i in range(grid.GetCellData().GetNumberOfArrays())}
# deal.II 9.4 writes cell data (chi, material_id) as values at the patch
# vertices, constant on each cell: accept either kind.
for name in ["psi", "H", "B", "M", "M1", "H1", "B_magnitude", "chi",
             "material_id"]:
    assert name in point_arrays | cell_arrays, \
        f"field {name} missing: {point_arrays | cell_arrays}"
assert grid.GetPointData().GetArray("B").GetNumberOfComponents() == 3
data = (grid.GetCellData() if "material_id" in cell_arrays
        else grid.GetPointData())
materials = set(vtk_to_numpy(data.GetArray("material_id")))
assert materials == {0.0, 1.0, 2.0, 3.0}, f"material ids {materials}"
print(f"{vtu}: {grid.GetNumberOfCells()} cells, fields ok")

rows = [r for r in csv.reader(open(os.path.join(folder, "field_line.csv")))
        if r and not r[0].startswith("#")][1:]
points = vtk.vtkPoints()
for r in rows:
    points.InsertNextPoint(float(r[0]), float(r[1]), 0.0)
probe_input = vtk.vtkPolyData()
probe_input.SetPoints(points)
probe = vtk.vtkProbeFilter()
probe.SetInputData(probe_input)
probe.SetSourceData(grid)
probe.Update()
B = vtk_to_numpy(probe.GetOutput().GetPointData().GetArray("B"))
worst = 0.0
scale = max(abs(float(r[2])) for r in rows)
for r, b in zip(rows, B):
    worst = max(worst, abs(b[0] - float(r[2])) / scale)
print(f"Bx from the VTU vs field_line.csv: largest difference {worst:.2e} "
      f"of max|Bx| = {scale:.4f} T")
# The VTU holds B at the patch vertices and VTK interpolates linearly, while
# field_line.csv evaluates the Q2 solution: they agree to the interpolation
# error of the 20^2 mesh, a few percent at most; a wrong field is off by O(1).
assert worst < 0.05, "the VTU's B does not match field_line.csv"
print("vtu_readback: PASSED")
