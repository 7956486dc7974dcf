#!/usr/bin/env python3
"""Output format = hdf5: run one cycle of a coupled scene (Config. 1 at 20^2)
with graphics every 40 steps, in the vtu and the hdf5 format on one rank and
in hdf5 on two ranks. Each series' .xdmf must list the same steps and times
as the .pvd, each listed .h5 file must hold the mesh (nodes, cells) and every
field of the .vtu, and the serial HDF5 values must equal the VTU values at
the same points (the same patches); on two ranks the files must cover all
cells once (the pieces written collectively into one file per step), and
ParaView's two XDMF readers must open both series with every step."""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

harvester, prm, mpiexec = sys.argv[1], sys.argv[2], sys.argv[3]
work = os.path.abspath("hdf5_readback")
os.makedirs(work, exist_ok=True)


def run(name, fmt, ranks):
    path = os.path.join(work, name + ".prm")
    with open(path, "w") as f:
        f.write(f"include {prm}\n"
                "subsection Excitation\n  set RMS cycles = 0, 1\nend\n"
                "subsection Time\n  set Output interval = 40\nend\n"
                f"subsection Output\n  set Output directory = {work}/{name}\n"
                f"  set Write graphics = true\n  set Output format = {fmt}\nend\n")
    command = [harvester, path]
    if ranks > 1:
        command = [mpiexec, "--allow-run-as-root", "--oversubscribe", "-np",
                   str(ranks)] + command
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"harvester ({name}) failed:\n{result.stdout}{result.stderr}")
    return os.path.join(work, name)


def xdmf_steps(folder, series):
    root = ET.parse(os.path.join(folder, series + ".xdmf")).getroot()
    steps = []
    for grid in root.iter("Grid"):
        if grid.get("GridType") != "Uniform":
            continue
        time = float(grid.find("Time").get("Value"))
        files = {item.text.strip().split(":")[0] for item in grid.iter("DataItem")}
        assert len(files) == 1, f"one .h5 file per step: {files}"
        names = [a.get("Name") for a in grid.findall("Attribute")]
        # Every data item's declared shape must be the dataset's (a
        # mismatch crashes ParaView's readers).
        file = files.pop()
        with h5py.File(os.path.join(folder, file), "r") as h5:
            for item in grid.iter("DataItem"):
                dataset = item.text.strip().split(":")[1].lstrip("/")
                declared = tuple(int(n) for n in item.get("Dimensions").split())
                assert h5[dataset].shape == declared, \
                    f"{file}:{dataset} is {h5[dataset].shape}, the .xdmf says {declared}"
        steps.append((time, file, names))
    return steps


def pvd_steps(folder, series):
    root = ET.parse(os.path.join(folder, series + ".pvd")).getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


vtu_run = run("vtu", "vtu", 1)
h5_run = run("hdf5", "hdf5", 1)
h5_parallel = run("hdf5_2_ranks", "hdf5", 2)
failures = 0
for series in ["solution", "field"]:
    pvd = pvd_steps(vtu_run, series)
    for folder, label in [(h5_run, "1 rank"), (h5_parallel, "2 ranks")]:
        steps = xdmf_steps(folder, series)
        # deal.II writes the XDMF times with 6 digits.
        assert len(steps) == len(pvd) and all(
            abs(a[0] - b[0]) <= 1e-5 * max(abs(b[0]), 1e-3)
            for a, b in zip(steps, pvd)), \
            f"{series} ({label}): the .xdmf times differ from the .pvd's"
        for (time, h5, names), (_, vtu) in zip(steps, pvd):
            reader = vtk.vtkXMLUnstructuredGridReader()
            reader.SetFileName(os.path.join(vtu_run, vtu))
            reader.Update()
            grid = reader.GetOutput()
            data = grid.GetPointData()
            vtu_names = {data.GetArrayName(i) for i in range(data.GetNumberOfArrays())}
            with h5py.File(os.path.join(folder, h5), "r") as f:
                assert "nodes" in f and "cells" in f, f"{h5}: no mesh"
                missing = vtu_names - set(names)
                assert not missing and set(names) <= set(f.keys()), \
                    f"{h5}: fields {missing} missing"
                assert f["cells"].shape[0] == grid.GetNumberOfCells(), \
                    f"{h5} ({label}): {f['cells'].shape[0]} cells, " \
                    f"the vtu has {grid.GetNumberOfCells()}"
                if label != "1 rank":
                    continue
                # The same patches in the same order: equal values.
                nodes = np.asarray(f["nodes"])
                points = vtk_to_numpy(grid.GetPoints().GetData())[:, :nodes.shape[1]]
                worst = np.abs(nodes - points).max()
                for name in vtu_names - {"subdomain"}:
                    a = np.asarray(f[name]).reshape(len(points), -1)
                    b = vtk_to_numpy(data.GetArray(name)).reshape(len(points), -1)
                    b = b[:, :a.shape[1]]
                    scale = max(np.abs(b).max(), 1e-300)
                    worst = max(worst, np.abs(a - b).max() / scale)
                if worst > 1e-6:
                    print(f"FAIL {series} t = {time}: HDF5 and VTU differ by {worst:.1e}")
                    failures += 1
        print(f"{series} ({label}): {len(steps)} steps, every .h5 with mesh and "
              f"{len(steps[0][2])} fields" +
              (", values equal to the VTU's" if label == "1 rank" else
               ", all cells"))

# ParaView itself, when its Python module is installed (python3-paraview; it
# conflicts with python3-vtk9 on Debian 12, so contrib/setup does not
# install it): both of its XDMF readers open the 2-rank series.
pvbatch = shutil.which("pvbatch")
if pvbatch:
    script = os.path.join(work, "paraview_check.py")
    with open(script, "w") as f:
        f.write("""import sys
from paraview.simple import XDMFReader, Xdmf3ReaderS, servermanager
for series in ["solution", "field"]:
    name = sys.argv[1] + "/" + series + ".xdmf"
    for kind, reader in [("XDMF", XDMFReader(FileNames=[name])),
                         ("XDMF3", Xdmf3ReaderS(FileName=[name]))]:
        reader.UpdatePipelineInformation()
        times = list(reader.TimestepValues)
        reader.UpdatePipeline(times[-1])
        data = servermanager.Fetch(reader)
        print("paraview", series, kind, len(times), data.GetNumberOfCells(),
              ",".join(sorted(reader.PointData.keys())))
""")
    result = subprocess.run([pvbatch, script, h5_parallel], capture_output=True,
                            text=True)
    lines = [l.split() for l in result.stdout.splitlines()
             if l.startswith("paraview ")]
    if "No module named 'paraview'" in result.stderr:
        # Debian 12's python3-paraview conflicts with python3-vtk9, which
        # the VTU tests need: without it pvbatch cannot script ParaView.
        print("pvbatch without its Python module (python3-paraview, which "
              "conflicts with python3-vtk9): the ParaView check is skipped")
    elif result.returncode != 0 or len(lines) != 4:
        print("FAIL ParaView could not open the .xdmf series:\n" + result.stdout +
              result.stderr[-2000:])
        failures += 1
    for _, series, kind, n_times, n_cells, names in lines:
        expected = len(pvd_steps(vtu_run, series))
        print(f"ParaView ({kind} reader) opens {series}.xdmf of the 2-rank run: "
              f"{n_times} steps, {n_cells} cells, fields {names}")
        if int(n_times) != expected:
            print(f"FAIL {series}: ParaView sees {n_times} steps, not {expected}")
            failures += 1
else:
    print("pvbatch not found: the ParaView check is skipped")
sys.exit(1 if failures else 0)
