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
    """frequencies, EMF RMS H and V (mV), and the scene's name (from the
    header line "# frequency sweep <name>: ...", else the file's name)."""
    with open(path) as f:
        lines = f.readlines()
    name = os.path.splitext(os.path.basename(path))[0]
    if lines and lines[0].startswith("# frequency sweep <"):
        name = lines[0].split("<", 1)[1].split(">", 1)[0]
    rows = list(csv.DictReader(l for l in lines if not l.startswith("#")))
    return ([float(r["frequency_Hz"]) for r in rows],
            [1e3 * float(r["emf_rms_horizontal_V"]) for r in rows],
            [1e3 * float(r["emf_rms_vertical_V"]) for r in rows], name)


fig, ax = plt.subplots(figsize=(6, 4) if len(sys.argv) <= 3 else (7.5, 5))
for k, path in enumerate(sys.argv[1:]):
    f, h, v, label = read(path)
    colour = "C%d" % k
    ax.plot(f, h, "o-", color=colour, label=label + " horizontal (H)")
    ax.plot(f, v, "s--", color=colour, label=label + " vertical (V)")
ax.set_xlabel("excitation frequency (Hz)")
ax.set_ylabel("EMF RMS (mV)")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])),
                         "sweep.png"), dpi=120)
