#!/usr/bin/env python3
"""First-mode frequency of a free oscillation from probes.csv, whose first two
probe columns are the elevations at the left and the right wall.

The antisymmetric part (eta_left - eta_right) / 2 holds the odd modes only;
a damped cosine A exp(-gamma t) cos(omega t + phi) + c is fitted to it by
least squares over t >= t_start (default: 0.25 s, after the start-up). The
fit's RMS residual, relative to A, says how clean the signal is: with
no-slip walls on a coarse mesh it is 4-7 % (the one-cell numerical boundary
layer), with slip walls below 1 %.

An earlier version took the mean period between zero crossings of the left
probe alone; a slow drift of the mean level biased it by up to 1 % with two
periods in the record (benchmarks/results/sloshing_notes_2026-12.md,
"Scenes and what they measure", free oscillation).

usage: frequency.py probes.csv [t_start]"""
import csv
import sys

import numpy as np
from scipy.optimize import curve_fit

rows = [r for r in csv.reader(open(sys.argv[1])) if r and not r[0].startswith("#")]
if len(rows[0]) < 3:
    sys.exit("probes.csv needs two probes (the left and the right wall)")
data = np.array([[float(x) for x in r[:3]] for r in rows[1:]])
t_start = float(sys.argv[2]) if len(sys.argv) > 2 else 0.25
t = data[:, 0]
y = (data[:, 1] - data[:, 2]) / 2
use = t >= t_start
if use.sum() < 20:
    sys.exit("too few samples after t_start")
t, y = t[use], y[use]


def model(t, amplitude, decay, omega, phase, offset):
    return amplitude * np.exp(-decay * t) * np.cos(omega * t + phase) + offset


# Start from the mean period between zero crossings.
centred = y - y.mean()
crossings = [t[i - 1] + (t[i] - t[i - 1]) * centred[i - 1] / (centred[i - 1] - centred[i])
             for i in range(1, len(t)) if centred[i - 1] > 0 >= centred[i]]
if len(crossings) < 2:
    sys.exit("fewer than two downward zero crossings after t_start")
omega0 = 2 * np.pi * (len(crossings) - 1) / (crossings[-1] - crossings[0])
p, _ = curve_fit(model, t, y, p0=[np.abs(centred).max(), 0.1, omega0, 0, 0], maxfev=20000)
residual = np.sqrt(np.mean((model(t, *p) - y) ** 2)) / abs(p[0])
print(f"frequency = {p[2] / (2 * np.pi):.5f} Hz, decay rate = {p[1]:.4f} 1/s, "
      f"fit residual = {residual:.1e} of the amplitude, over t = {t[0]:.3f} ... {t[-1]:.3f} s")
