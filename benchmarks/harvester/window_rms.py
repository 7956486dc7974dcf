#!/usr/bin/env python3
"""EMF RMS of both windings over excitation cycles [N1, N2] from a run's
flux_linkage.csv, as CoilEmf computes it (Eqs. 2.14-2.19), for any window:

  window_rms.py [--settling T_S] [--resample DT | --samples-per-cycle S]
                RUN_DIR FREQUENCY N1 N2 [RUN_DIR ...]

With <Excitation/Settling time> = T_S the cycles count from T_S. With
--resample DT the linkage is first interpolated (linearly) onto the times
start + k DT of the window, so the EMF is the central difference over DT
instead of over each step: a low-pass that separates the slosh from the
content that changes from one step to the next (doc/harvester.md, the
vertical winding); "steps" then counts the DT intervals. With
--samples-per-cycle S, DT = 1/(S FREQUENCY): the grid lands on the window's
end, and the figures are the harvester's own resampled RMS
(<Excitation/EMF samples per cycle>, summary.json) of the same window.

The EMF of a step is the central difference of the linkage over it; a step
cut by a window end counts with the part inside (the linkage taken linear
over the step). A run that stopped before the window's end (a run in
progress: the harvester rewrites flux_linkage.csv at every progress report)
prints the part it has and says so. One line per run: the window, the
EMF RMS horizontal and vertical (mV), the steps in the window.
"""
import math
import os
import sys


def read_linkage(path):
    times, linkage = [], []
    for line in open(path):
        if line.startswith("#") or line.startswith("t,"):
            continue
        t, h, v = (float(x) for x in line.split(","))
        times.append(t)
        linkage.append((h, v))
    return times, linkage


def window_rms(times, linkage, start, end):
    sums = [0.0, 0.0]
    duration, steps = 0.0, 0
    for n in range(len(times) - 1):
        t0, t1 = times[n], times[n + 1]
        a, b = max(t0, start), min(t1, end)
        if b <= a:
            continue
        dt = t1 - t0
        for w in range(2):
            rate = (linkage[n + 1][w] - linkage[n][w]) / dt
            sums[w] += rate * rate * (b - a)
        duration += b - a
        steps += 1
    if duration <= 0:
        return float("nan"), float("nan"), 0, 0.0
    return (math.sqrt(sums[0] / duration), math.sqrt(sums[1] / duration),
            steps, duration)


def resample(times, linkage, start, end, step):
    """The linkage at start + k step within [start, end] and the run's
    times (linear between the run's samples)."""
    grid, values = [], []
    n = 0
    k = 0
    while True:
        t = start + k * step
        if t > min(end, times[-1]) * (1 + 1e-12):
            break
        k += 1
        if t < times[0]:
            continue
        while n + 1 < len(times) - 1 and times[n + 1] < t:
            n += 1
        t0, t1 = times[n], times[n + 1]
        s = (t - t0) / (t1 - t0) if t1 > t0 else 0.0
        s = min(max(s, 0.0), 1.0)
        grid.append(t)
        values.append(tuple((1 - s) * linkage[n][w] + s * linkage[n + 1][w]
                            for w in range(2)))
    return grid, values


def main():
    args = sys.argv[1:]
    settling, resample_step = 0.0, 0.0
    samples_per_cycle = 0
    while args and args[0] in ("--settling", "--resample",
                               "--samples-per-cycle"):
        if len(args) < 2:
            sys.exit(__doc__)
        if args[0] == "--settling":
            settling = float(args[1])
        elif args[0] == "--resample":
            resample_step = float(args[1])
            if not resample_step > 0:
                sys.exit("window_rms.py: need --resample DT > 0")
        else:
            samples_per_cycle = int(args[1])
            if samples_per_cycle < 3:
                sys.exit("window_rms.py: need --samples-per-cycle S >= 3")
        args = args[2:]
    if len(args) < 4:
        sys.exit(__doc__)
    frequency = float(args[1])
    first, last = int(args[2]), int(args[3])
    if not (frequency > 0 and 0 <= first < last and settling >= 0):
        sys.exit("window_rms.py: need FREQUENCY > 0, 0 <= N1 < N2 and "
                 "T_S >= 0")
    start, end = settling + first / frequency, settling + last / frequency
    if samples_per_cycle > 0:
        resample_step = 1 / (samples_per_cycle * frequency)
    for run in [args[0]] + args[4:]:
        times, linkage = read_linkage(os.path.join(run, "flux_linkage.csv"))
        samples = (resample(times, linkage, start, end, resample_step)
                   if resample_step > 0 and len(times) > 1 else
                   (times, linkage))
        h, v, steps, duration = window_rms(*samples, start, end)
        partial = ("" if times and times[-1] >= end * (1 - 1e-9) else
                   " (partial: the run has reached t = %.4f s)" %
                   (times[-1] if times else 0))
        print("%s: cycles %d-%d, EMF RMS H %.4f mV, V %.4f mV, %d steps%s" %
              (run, first, last, 1e3 * h, 1e3 * v, steps, partial))


if __name__ == "__main__":
    main()
