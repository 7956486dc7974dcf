#!/usr/bin/env python3
"""Linear sloshing in a rectangular tank forced from rest in the tank frame
(doc/sloshing.md, "The linear solution the Faltinsen scene is compared
with"), and the error of a run's probes.csv.

Tank x in [-L/2, L/2], depth h, shaker x_b = A sin(w t) applied as the body
force -x_b'' from rest (fluid at rest in the tank frame at t = 0). With
xi = x + L/2, k_n = n pi / L and the forcing potential x'' x expanded in
cos(k_n xi) (only odd n: x = sum c_n cos(k_n xi), c_n = -4 L / (n pi)^2),
each mode obeys eta_n'' + w_n^2 eta_n = Q_n sin(w t) with w_n^2 = g k_n
tanh(k_n h) and Q_n = (w_n^2 / g) c_n A w^2, so from rest
eta_n = Q_n / (w_n^2 - w^2) (sin(w t) - (w / w_n) sin(w_n t)).
The probe is the column sum of the first cell column, so the series is
averaged over [0, dx]: cos(k_n xi) -> sin(k_n dx) / (k_n dx).

usage: faltinsen_linear.py probes.csv L h A f [g] [dx] [n_modes] [--windows=T1,T2,..]
prints elevation_error_rms_rel = RMS_t(eta - eta_lin) / max|eta_lin|, over
the whole record and, with --windows, over each [0, T_i] (the peak taken
over the same window).
"""
import csv
import math
import sys

windows = [float(v) for a in sys.argv if a.startswith("--windows=")
           for v in a.split("=", 1)[1].split(",")]
sys.argv = [a for a in sys.argv if not a.startswith("--windows=")]
path = sys.argv[1]
L, h, A, f = (float(v) for v in sys.argv[2:6])
g = float(sys.argv[6]) if len(sys.argv) > 6 else 9.81
dx = float(sys.argv[7]) if len(sys.argv) > 7 else 0.0
n_modes = int(sys.argv[8]) if len(sys.argv) > 8 else 2000
w = 2 * math.pi * f

modes = []
for n in range(1, 2 * n_modes, 2):
    k = n * math.pi / L
    wn = math.sqrt(g * k * math.tanh(k * h))
    c = -4 * L / (n * math.pi) ** 2
    q = wn ** 2 / g * c * A * w ** 2
    average = math.sin(k * dx) / (k * dx) if dx > 0 else 1.0
    modes.append((wn, q / (wn ** 2 - w ** 2) * average))

def eta(t):
    return sum(a * (math.sin(w * t) - w / wn * math.sin(wn * t))
               for wn, a in modes)

times, numerical = [], []
with open(path) as file:
    rows = [r for r in csv.reader(file) if r and not r[0].startswith("#")]
for r in rows[1:]:
    times.append(float(r[0]))
    numerical.append(float(r[1]) - h)
exact = [eta(t) for t in times]
peak = max(abs(e) for e in exact)
rms = math.sqrt(sum((a - b) ** 2 for a, b in zip(numerical, exact)) / len(exact))
print(f"w_1 = {math.sqrt(g * math.pi / L * math.tanh(math.pi * h / L)):.6f} rad/s, "
      f"w = {w:.6f} rad/s, {len(modes)} odd modes, {len(times)} samples to t = {times[-1]:.3f} s")
print(f"max |eta_lin| = {peak:.6e} m, max |eta| = {max(abs(v) for v in numerical):.6e} m")
print(f"elevation_error_rms_rel = {rms / peak:.4e}")
for end in windows:
    pairs = [(a, b) for t, a, b in zip(times, numerical, exact) if t <= end + 1e-12]
    if not pairs or times[-1] < end - 1e-9:
        print(f"[0, {end:g}]: not reached (record ends at t = {times[-1]:.3f} s)")
        continue
    window_peak = max(abs(b) for _, b in pairs)
    window_rms = math.sqrt(sum((a - b) ** 2 for a, b in pairs) / len(pairs))
    print(f"elevation_error_rms_rel[0, {end:g}] = {window_rms / window_peak:.4e}")
