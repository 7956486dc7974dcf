#!/usr/bin/env python3
"""First-mode frequency from probes.csv (column 1: the left wall): the mean
period between successive downward zero crossings of eta - mean(eta),
located by linear interpolation, skipping the first half period.
usage: frequency.py probes.csv"""
import csv
import sys

rows = [r for r in csv.reader(open(sys.argv[1])) if r and not r[0].startswith("#")]
t = [float(r[0]) for r in rows[1:]]
y = [float(r[1]) for r in rows[1:]]
mean = sum(y) / len(y)
crossings = []
for i in range(1, len(t)):
    a, b = y[i - 1] - mean, y[i] - mean
    if a > 0 >= b:
        crossings.append(t[i - 1] + (t[i] - t[i - 1]) * a / (a - b))
periods = [b - a for a, b in zip(crossings, crossings[1:])]
if not periods:
    sys.exit("fewer than two downward zero crossings")
print(f"{len(periods)} periods, frequency = {1 / (sum(periods) / len(periods)):.5f} Hz")
