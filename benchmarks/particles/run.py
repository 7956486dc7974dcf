#!/usr/bin/env python3
"""Particle-scale benchmarks (chapter 4); see README.md in this folder.

  run.py equilibrium HARVESTER [--alphas 1,2,3,4,5] [--eq 7500] [--samp 15000]
      Fig. 4.2 at lambda = 3, phi = 0.1 (prm/md_equilibrium_mono.prm with
      shorter runs): M_theta/M_sat against MMF2 and the Langevin law.
  run.py timing HARVESTER [--sizes 1000,2197,5832] [--solvers pppm/dipole,ewald/disp]
                [--ranks 1,2] [--steps 200]
      Wall time per 1000 steps (the first 20% of the steps excluded).
  run.py plot
      Fig. 4.2 from particles_equilibrium.txt with MMF2 and the Langevin law
      (particles_fig42.png).
  run.py ladder HARVESTER PRM NAME [--set 'Entry = value' ...] [--ranks 1]
      A ladder scene (Particles/Ladder entry, prm/md_*_ladder.prm) with the
      given Particles entries overridden, run with mpirun -np RANKS (the
      points spread over the ranks); a killed ladder resumes. Its
      ladder_mean.csv is copied to particles_ladder_NAME.csv.
  run.py plot-ladders
      Figs. 4.5-4.7, 4.10 and 4.3 (machine-sized) from the committed
      particles_ladder_*.csv: M_x, M_y against alpha per shear rate and the
      magnetization components against the field angle, for small and for
      large particles; M against phi_l and against alpha per phi_l with
      MMF2 (particles_ladders.png).
  run.py error RUN_DIR [--blocks 10]
      Standard error of M_theta against the length of the sampled run, from
      one run's magnetization.csv.
Tables go to stdout and to benchmarks/results/particles_*.txt.
"""
import argparse, json, math, os, subprocess, sys, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
results = os.path.join(root, 'benchmarks', 'results')


def langevin(a):
    return a / 3 - a**3 / 45 if abs(a) < 1e-3 else 1 / math.tanh(a) - 1 / a


def scene(work, name, base, settings):
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, name + '.prm')
    with open(path, 'w') as f:
        f.write('include %s\n' % os.path.join(root, 'prm', base))
        f.write('subsection Scene\n  set Name = %s\nend\n' % name)
        f.write('subsection Particles\n')
        for k, v in settings.items():
            f.write('  set %s = %s\n' % (k, v))
        f.write('end\nsubsection Output\n  set Output directory = %s\n'
                '  set Write graphics = false\nend\n' % os.path.join(work, name))
    return path


def run(harvester, prm, ranks=1):
    cmd = [harvester, prm]
    if ranks > 1:
        cmd = ['mpirun', '--allow-run-as-root', '--oversubscribe', '-np',
               str(ranks)] + cmd
    start = time.time()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.time() - start


def write(name, lines):
    os.makedirs(results, exist_ok=True)
    text = '\n'.join(lines) + '\n'
    with open(os.path.join(results, name), 'w') as f:
        f.write(text)
    print(text)


def equilibrium(a):
    work = os.path.abspath(a.work)
    lines = ['# Fig. 4.2 point set: lambda = 3, phi = 0.1, N = 1000, pppm/dipole '
             'acc 1e-4 rc 7, dt* = 0.002, %d + %d steps (t* = %g + %g), 10 blocks'
             % (a.eq, a.samp, 0.002 * a.eq, 0.002 * a.samp),
             '# alpha  M_theta/M_sat  SE  MMF2  (M-MMF2)/MMF2[%]  Langevin  '
             'C_avg  ms/step']
    for alpha in [float(x) for x in a.alphas.split(',')]:
        name = 'eq_alpha_%g' % alpha
        prm = scene(work, name, 'md_equilibrium_mono.prm',
                    {'Langevin parameter': alpha, 'Equilibration steps': a.eq,
                     'Sampling steps': a.samp, 'Cluster interval': 500,
                     'Snapshot interval': 0})
        summary = os.path.join(work, name, 'summary.json')
        # A finished point (its summary.json is written last) is not rerun:
        # a killed ladder resumes at the point that was running.
        if not os.path.exists(summary):
            run(a.harvester, prm)
        s = json.load(open(summary))
        m = s['magnetization_over_M_sat']
        mt, mmf2 = m['M_theta'], m['mmf2']
        lines.append('%5.2f  %.4f  %.4f  %.4f  %+6.2f  %.4f  %.4f  %.2f' % (
            alpha, mt['mean'], mt['standard_error'], mmf2,
            100 * (mt['mean'] - mmf2) / mmf2, m['langevin_law'],
            s['cluster_average_size']['mean'], s['ms_per_step']))
        write(a.table, lines)


def timing(a):
    work = os.path.abspath(a.work)
    lines = ['# wall time per 1000 steps (s), alpha = 1, lambda = 3, phi = 0.1, '
             'acc 1e-4; pppm rc 7, ewald/disp rc 8 (10 at N >= 2197); %d steps, '
             'setup and the first 20%% excluded' % a.steps,
             '# N  solver  ranks  s_per_1000_steps']
    for n in [int(x) for x in a.sizes.split(',')]:
        for solver in a.solvers.split(','):
            for ranks in [int(x) for x in a.ranks.split(',')]:
                cutoff = 7 if solver == 'pppm/dipole' else (8 if n < 2197 else 10)
                seconds = []
                try:
                  for steps in (a.steps // 5, a.steps):
                    name = 'time_%d_%s_%d_%d' % (n, solver.replace('/', '_'),
                                                 ranks, steps)
                    prm = scene(work, name, 'md_equilibrium_mono.prm',
                                {'Number of particles': n,
                                 'Dipolar solver': solver,
                                 'Real-space cutoff': cutoff,
                                 'Equilibration steps': 0,
                                 'Sampling steps': steps,
                                 'Number of blocks': 2,
                                 'Cluster interval': steps,
                                 'Snapshot interval': 0})
                    run(a.harvester, prm, ranks)
                    s = json.load(open(os.path.join(work, name, 'summary.json')))
                    w = s['wall_time_s']
                    seconds.append(w['equilibration'] + w['sampling'])
                except subprocess.CalledProcessError:
                    lines.append('%5d  %-11s  %d  failed' % (n, solver, ranks))
                    continue
                per_1000 = (seconds[1] - seconds[0]) / (0.8 * a.steps) * 1000
                lines.append('%5d  %-11s  %d  %.2f' % (n, solver, ranks, per_1000))
                write('particles_timing.txt', lines)


def error(a):
    rows = [l.split(',') for l in open(os.path.join(a.run_dir, 'magnetization.csv'))
            if l[0].isdigit()]
    m = [float(r[5]) for r in rows]
    t = [float(r[1]) for r in rows]
    dt = t[1] - t[0]
    lines = ['# standard error of M_theta/M_sat (%d blocks) against the sampled '
             'length, from %s' % (a.blocks, a.run_dir), '# t*  mean  SE']
    n = len(m)
    length = n
    sizes = []
    while length >= 10 * a.blocks:
        sizes.append(length)
        length //= 2
    for length in reversed(sizes):
        b = length // a.blocks
        means = [sum(m[k * b:(k + 1) * b]) / b for k in range(a.blocks)]
        mu = sum(means) / a.blocks
        se = math.sqrt(sum((x - mu)**2 for x in means) / (a.blocks - 1) / a.blocks)
        lines.append('%8.1f  %.4f  %.4f' % (length * dt, mu, se))
    write('particles_error_vs_length.txt', lines)


def ladder(a):
    work = os.path.abspath(a.work)
    settings = dict((x.split('=')[0].strip(), x.split('=', 1)[1].strip())
                    for x in a.set)
    base = os.path.abspath(a.prm)
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, a.name + '.prm')
    with open(path, 'w') as f:
        f.write('include %s\n' % base)
        f.write('subsection Particles\n')
        for k, v in settings.items():
            f.write('  set %s = %s\n' % (k, v))
        f.write('end\nsubsection Output\n  set Output directory = %s\n'
                '  set Write graphics = false\nend\n' % os.path.join(work, a.name))
    start = time.time()
    run(a.harvester, path, a.ranks)
    table = os.path.join(work, a.name, 'ladder_mean.csv')
    text = open(table).read()
    header = '# %s with %s, %d rank(s), %.0f s wall\n' % (
        os.path.basename(a.prm), ', '.join('%s = %s' % kv for kv in settings.items())
        or 'its own settings', a.ranks, time.time() - start)
    os.makedirs(results, exist_ok=True)
    with open(os.path.join(results, 'particles_ladder_%s.csv' % a.name), 'w') as f:
        f.write(header + text)
    print(header + text)


def mmf2(alpha, lam=3.0, phi=0.1):
    chi = 8 * lam * phi
    l = langevin(alpha)
    dl = 1 / alpha**2 - 1 / math.sinh(alpha)**2
    return langevin(alpha + chi * l + chi**2 / 16 * l * dl)


def plot(a):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    rows = [l.split() for l in open(os.path.join(results, 'particles_equilibrium.txt'))
            if not l.startswith('#')]
    al = [float(r[0]) for r in rows]
    m = [float(r[1]) for r in rows]
    se = [float(r[2]) for r in rows]
    x = [0.05 * k for k in range(1, 161)]
    plt.figure(figsize=(5, 3.6))
    plt.plot(x, [mmf2(v) for v in x], '-', label='MMF2 (lambda = 3, phi = 0.1)')
    plt.plot(x, [langevin(v) for v in x], '--', label='Langevin (ideal)')
    plt.errorbar(al, m, yerr=[3 * s for s in se], fmt='o', capsize=3,
                 label='MD, N = 1000, PPPM (3 SE bars)')
    plt.xlabel('alpha')
    plt.ylabel('M / M_sat')
    plt.legend(loc='lower right')
    plt.tight_layout()
    plt.savefig(os.path.join(results, 'particles_fig42.png'), dpi=120)


def read_ladder(name):
    path = os.path.join(results, 'particles_ladder_%s.csv' % name)
    if not os.path.exists(path):
        return None
    lines = [l for l in open(path) if not l.startswith('#')]
    header = lines[0].strip().split(',')
    rows = [dict(zip(header, map(float, l.strip().split(',')))) for l in lines[1:]]
    return rows


def plot_ladders(a):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.6))
    axes = axes.flatten()

    # Errors: the block errors (one replica per point), 1 SE bars.
    def bars(ax, rows, x, key, label, fmt):
        ax.errorbar([r[x] for r in rows], [r[key] for r in rows],
                    yerr=[r[key + '_se_blocks'] for r in rows], fmt=fmt,
                    capsize=3, label=label)

    def shear_field(ax, prefix, title):
        for name, style in ((prefix + 'gamma0.1', '-'), (prefix + 'gamma1', '--')):
            rows = read_ladder(name)
            if rows:
                gamma = name.split('gamma')[1]
                bars(ax, rows, 'value', 'Mx', 'M_x, gamma* = %s' % gamma, 'o' + style)
                bars(ax, rows, 'value', 'My', 'M_y, gamma* = %s' % gamma, 's' + style)
        ax.set_xlabel('alpha')
        ax.set_ylabel('M / M_sat')
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)

    def field_direction(ax, name, title):
        rows = read_ladder(name)
        if rows:
            for key, fmt in (('Mx', 'o-'), ('My', 's-'), ('M_theta', '^-'),
                             ('M_theta_minus_pi_half', 'v-'), ('M_magnitude', 'd-')):
                bars(ax, rows, 'value', key, key, fmt)
        ax.set_xlabel('theta (deg)')
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)

    shear_field(axes[0], 'shear_field_',
                'Sec. 4.3.1 small: lambda_s = 1.32, phi = 0.1, H along y')
    field_direction(axes[1], 'field_direction_gamma0.1',
                    'Sec. 4.3.2 small: alpha = 1, gamma* = 0.1')
    rows = read_ladder('bidisperse_alpha1')
    if rows:
        bars(axes[2], rows, 'value', 'M_theta', 'MD', 'o')
        axes[2].plot([r['value'] for r in rows], [r['mmf2'] for r in rows], 'x--',
                     label='MMF2 (bidisperse)')
        axes[2].plot([r['value'] for r in rows], [r['langevin_law'] for r in rows],
                     '+:', label='Langevin')
    axes[2].set_xlabel('phi_l')
    axes[2].set_title('Sec. 4.2.2: phi = 0.07, alpha = 1', fontsize=9)
    axes[2].legend(fontsize=7)
    shear_field(axes[3], 'large_shear_field_',
                'Sec. 4.3.1 large: lambda_l = 5.41, phi_l = 0.1, N = 216')
    field_direction(axes[4], 'large_field_direction_alpha4_gamma1',
                    'Sec. 4.3.2 large: alpha = 4, gamma* = 1, N = 216')
    ax = axes[5]
    for phil, fmt in (('0', 'o'), ('0.035', 's'), ('0.07', '^')):
        rows = read_ladder('bidisperse_phil%s_alpha' % phil)
        if rows:
            bars(ax, rows, 'value', 'M_theta', 'MD, phi_l = %s' % phil, fmt)
            ax.plot([r['value'] for r in rows], [r['mmf2'] for r in rows],
                    fmt[0] + '--', mfc='none', label='MMF2, phi_l = %s' % phil)
    ax.set_xlabel('alpha')
    ax.set_ylabel('M / M_sat')
    ax.set_title('Fig. 4.3: phi = 0.07, N = 1000', fontsize=9)
    ax.legend(fontsize=7)
    plt.tight_layout()
    plt.savefig(os.path.join(results, 'particles_ladders.png'), dpi=110)


p = argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter)
sub = p.add_subparsers(dest='what', required=True)
e = sub.add_parser('equilibrium')
e.add_argument('harvester')
e.add_argument('--alphas', default='1,2,3,4,5')
e.add_argument('--eq', type=int, default=7500)
e.add_argument('--samp', type=int, default=15000)
e.add_argument('--work', default='particles_benchmark')
e.add_argument('--table', default='particles_equilibrium.txt')
t = sub.add_parser('timing')
t.add_argument('harvester')
t.add_argument('--sizes', default='1000,2197,5832')
t.add_argument('--solvers', default='pppm/dipole,ewald/disp')
t.add_argument('--ranks', default='1,2')
t.add_argument('--steps', type=int, default=200)
t.add_argument('--work', default='particles_benchmark')
sub.add_parser('plot')
sub.add_parser('plot-ladders')
l = sub.add_parser('ladder')
l.add_argument('harvester')
l.add_argument('prm')
l.add_argument('name')
l.add_argument('--set', action='append', default=[])
l.add_argument('--ranks', type=int, default=1)
l.add_argument('--work', default='particles_benchmark')
r = sub.add_parser('error')
r.add_argument('run_dir')
r.add_argument('--blocks', type=int, default=10)
a = p.parse_args()
{'equilibrium': equilibrium, 'timing': timing, 'error': error,
 'plot': plot, 'ladder': ladder, 'plot-ladders': plot_ladders}[a.what](a)
