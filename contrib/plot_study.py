#!/usr/bin/env python3
"""study.png next to a design study's study.csv (DesignStudy,
doc/design_study.md), in the manner of Figs. 3.2a-d of the dissertation:
(a) each value's EMF RMS against the excitation frequency (its v<value>/
curve.csv; the winding(s) searched), (b) the resonant frequency and (c) the
largest EMF RMS against the varied entry, both windings.

usage: plot_study.py RESULTS/study.csv
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def rows_of(path):
    """The rows of a CSV file whose comment lines start with '#', and the
    first comment line."""
    with open(path) as f:
        lines = f.readlines()
    comment = lines[0] if lines and lines[0].startswith("#") else ""
    return list(csv.DictReader(l for l in lines if not l.startswith("#"))), comment


study = sys.argv[1]
folder = os.path.dirname(os.path.abspath(study))
rows, comment = rows_of(study)
entry = comment.split("<", 2)[2].split(">", 1)[0] if comment.count("<") >= 2 else "value"
values = [float(r["value"]) for r in rows]
windings = ("horizontal", "vertical")
styles = {"horizontal": ("o-", "H"), "vertical": ("s--", "V")}

fig, axes = plt.subplots(1, 3, figsize=(14, 4))
for k, r in enumerate(rows):
    curve = os.path.join(folder, r["folder"], "curve.csv")
    if not os.path.exists(curve):
        continue
    points, _ = rows_of(curve)
    f = [float(p["frequency_Hz"]) for p in points]
    for w in windings:
        if math.isnan(float(r["resonance_frequency_%s_Hz" % w])):
            continue
        marker, label = styles[w]
        axes[0].plot(f, [1e3 * float(p["emf_rms_%s_V" % w]) for p in points],
                     marker, color="C%d" % (k % 10), markersize=3,
                     label="%s = %s (%s)" % (entry, r["folder"][1:], label))
axes[0].set_xlabel("excitation frequency (Hz)")
axes[0].set_ylabel("EMF RMS (mV)")
axes[0].legend(fontsize=6)
for w in windings:
    marker, label = styles[w]
    axes[1].plot(values, [float(r["resonance_frequency_%s_Hz" % w]) for r in rows],
                 marker, label=label)
    axes[2].plot(values, [1e3 * float(r["emf_max_%s_V" % w]) for r in rows],
                 marker, label=label)
axes[1].set_ylabel("resonant frequency (Hz)")
axes[2].set_ylabel("largest EMF RMS (mV)")
for ax in axes[1:]:
    ax.set_xlabel(entry)
    ax.legend(fontsize=8)
for ax in axes:
    ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(folder, "study.png"), dpi=110)
