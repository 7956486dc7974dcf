#!/usr/bin/env python3
"""sweep.png next to a sweep.csv: the EMF RMS of both windings against the
excitation frequency (as Figs. 2.15-2.18 of the dissertation).

usage: plot_sweep.py RESULTS/sweep.csv [more sweep.csv, overlaid]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read(path):
    with open(path) as f:
        rows = [r for r in csv.DictReader(l for l in f if not l.startswith("#"))]
    return ([float(r["frequency_Hz"]) for r in rows],
            [1e3 * float(r["emf_rms_horizontal_V"]) for r in rows],
            [1e3 * float(r["emf_rms_vertical_V"]) for r in rows])


fig, ax = plt.subplots(figsize=(6, 4))
for path in sys.argv[1:]:
    f, h, v = read(path)
    label = os.path.basename(os.path.dirname(os.path.abspath(path)))
    ax.plot(f, h, "o-", label=label + " horizontal (H)")
    ax.plot(f, v, "s--", label=label + " vertical (V)")
ax.set_xlabel("excitation frequency (Hz)")
ax.set_ylabel("EMF RMS (mV)")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])),
                         "sweep.png"), dpi=120)
