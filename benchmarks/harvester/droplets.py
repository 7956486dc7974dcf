#!/usr/bin/env python3
"""Droplet measures of runs over excitation cycles N1..N2 (doc/harvester.md,
"Surface tension and droplets").

  droplets.py FREQUENCY_HZ N1 N2 RUN_DIR [RUN_DIR ...]

From each run's steps.csv (Time/Step log = true): the time means and maxima
of `fragments` (the liquid bodies but the largest) and `detached_volume_rel`
over t in (N1 / f, N2 / f]; from interface.pvd (graphics on), the mean and
largest total length of the PLIC segments over the same window.
"""
import csv
import os
import re
import sys


def step_measures(run, t1, t2):
    rows = [r for r in csv.reader(open(os.path.join(run, "steps.csv")))
            if r and not r[0].startswith("#")]
    head = rows[0]
    it, idt = head.index("t"), head.index("dt")
    i_n, i_v = head.index("fragments"), head.index("detached_volume_rel")
    span = n_sum = v_sum = n_max = v_max = 0.
    for r in rows[1:]:
        t, dt = float(r[it]), float(r[idt])
        if t1 < t <= t2:
            n, v = float(r[i_n]), float(r[i_v])
            span += dt
            n_sum += dt * n
            v_sum += dt * v
            n_max, v_max = max(n_max, n), max(v_max, v)
    if span == 0:
        return None
    return n_sum / span, n_max, v_sum / span, v_max


def interface_length(run, t1, t2):
    pvd = os.path.join(run, "interface.pvd")
    if not os.path.exists(pvd):
        return None
    import vtk
    lengths = []
    for t, name in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"',
                              open(pvd).read()):
        if not t1 <= float(t) <= t2:
            continue
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(os.path.join(run, name))
        reader.Update()
        grid = reader.GetOutput()
        total = 0.
        for c in range(grid.GetNumberOfCells()):
            ids = grid.GetCell(c).GetPointIds()
            a = grid.GetPoint(ids.GetId(0))
            b = grid.GetPoint(ids.GetId(1))
            total += ((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5
        lengths.append(total)
    if not lengths:
        return None
    return sum(lengths) / len(lengths), max(lengths), len(lengths)


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    f, n1, n2 = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
    t1, t2 = n1 / f, n2 / f
    for run in sys.argv[4:]:
        m = step_measures(run, t1, t2)
        line = "%s: cycles %g-%g" % (run, n1, n2)
        if m:
            line += (", fragments mean %.3f max %d, detached volume mean "
                     "%.2e max %.2e" % (m[0], m[1], m[2], m[3]))
        else:
            line += ", no steps.csv rows in the window"
        length = interface_length(run, t1, t2)
        if length:
            line += (", interface length mean %.4f m max %.4f m (%d samples)"
                     % length)
        print(line)


if __name__ == "__main__":
    main()
