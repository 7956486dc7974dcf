#!/usr/bin/env python3
"""Plot a flow scene's probes.csv: the free-surface elevation at each probe
against time, minus the mean level, with the reference solution where the
scene wrote one.

  plot_probes.py PROBES_CSV MEAN_LEVEL_M OUT_PNG [TITLE]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    path, mean, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
    title = sys.argv[4] if len(sys.argv) > 4 else path
    rows = [r for r in csv.reader(open(path)) if r and not r[0].startswith("#")]
    header, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    t = [r[0] for r in data]
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for c in range(1, len(header)):
        style = "k--" if header[c].startswith("reference") else "-"
        ax.plot(t, [1e3 * (r[c] - mean) for r in data], style, lw=1,
                label=header[c])
    ax.set_xlabel("t (s)")
    ax.set_ylabel("elevation (mm)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()
