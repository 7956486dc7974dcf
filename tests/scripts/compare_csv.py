#!/usr/bin/env python3
"""compare_csv.py A.csv B.csv TOL: two CSV files with the same header agree
when |a - b| <= TOL * scale everywhere, the scale of a column being the
largest magnitude in A among the components of its vector (Bx and By share
max |B|, Hx and Hy max |H|; a column of round-off zeros is not compared with
itself)."""
import sys

def read(name):
    rows = [l.strip().split(",") for l in open(name)
            if l.strip() and not l.startswith("#")]
    return rows[0], [[float(v) for v in r] for r in rows[1:]]

header_a, a = read(sys.argv[1])
header_b, b = read(sys.argv[2])
tolerance = float(sys.argv[3])
assert header_a == header_b and len(a) == len(b), "different shapes"
def group(name):
    return name[:-1] if len(name) > 1 else "coordinates"

scales = {}
for j, name in enumerate(header_a):
    largest = max(abs(r[j]) for r in a)
    scales[group(name)] = max(scales.get(group(name), 0.0), largest)
worst = 0.0
for j, name in enumerate(header_a):
    scale = scales[group(name)] or 1.0
    difference = max(abs(ra[j] - rb[j]) for ra, rb in zip(a, b)) / scale
    worst = max(worst, difference)
    print(f"{name}: largest difference {difference:.2e} of max |{group(name)}|")
print("PASSED" if worst <= tolerance else "FAILED", f"(tolerance {tolerance})")
sys.exit(0 if worst <= tolerance else 1)
