#!/usr/bin/python3
"""The goal row from run_ab.sh's CSVs: per file the setup share (PPE setup over PPE, by process
CPU and by wall) with a full setup every step and with reuse (the run's one full setup included,
as in session 12), their ratio, the reused steps' setup CPU, the PPE CPU per step, us per
particle-step (wall) and iterations. usage: summarise.py CSV... > summary.txt"""
import csv
import sys


def rows(path):
    with open(path) as f:
        load = next((l.split(':', 1)[1].strip() for l in f if l.startswith('# load_average')), '')
    with open(path) as f:
        body = [l for l in f if not l.startswith('#')]
    return load, {r['reuse']: r for r in csv.DictReader(body)}


print('file | load at start | share CPU full -> reuse (ratio) | share wall full -> reuse (ratio) | '
      'reused setup CPU ms/step | PPE CPU ms/step full / reuse | us/particle-step full / reuse | '
      'iterations full / reuse')
for path in sys.argv[1:]:
    load, r = rows(path)
    off, on = r['0'], r['1']
    sc0, sc1 = float(off['setup_share_cpu']), float(on['setup_share_cpu'])
    sw0, sw1 = float(off['setup_share']), float(on['setup_share'])
    steps = int(on['steps'])
    full = int(on['full_setups'])
    # The reused steps' setup CPU: the run's total less its full setups' (taken at the off row's
    # per-step setup CPU, the same full setup).
    reused = (float(on['ppe_setup_cpu_s']) * steps - full * float(off['ppe_setup_cpu_s'])) / max(steps - full, 1)
    print(f"{path.split('/')[-1]} | {load} | {sc0:.3f} -> {sc1:.3f} ({sc1 / sc0:.3f}) | "
          f"{sw0:.3f} -> {sw1:.3f} ({sw1 / sw0:.3f}) | {1e3 * reused:.2f} | "
          f"{1e3 * float(off['ppe_cpu_s']):.1f} / {1e3 * float(on['ppe_cpu_s']):.1f} | "
          f"{off['step_us_per_particle']} / {on['step_us_per_particle']} | "
          f"{off['iterations']} / {on['iterations']}")
