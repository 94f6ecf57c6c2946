#!/usr/bin/python3
"""One Markdown table row per `pamg-mps tank` run directory (docs/history/tank-log.md's results
tables).

usage: tank_run_row.py RUN_DIR [RUN_DIR ...]

Columns: liquid particles, l0/D, steps per revolution, revolutions (steady or not), Np*Re as the
mean and range over the last revolution of torque.csv, the pressure part of the torque (same
window), s/step, PPE and viscous iterations and time shares (summary.json), the swept band's
count at the start, after 3 steps and over the last revolution against a uniform liquid's
(ring.csv; the band grown by l0 too when ring.csv has it), and the liquid's torque on the tank
over the drive torque (torque_balance.json of `pamg-mps tank --torque-balance`, when present).
"""
import csv
import json
import os
import sys


def row(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    t = list(csv.DictReader(open(os.path.join(d, "torque.csv"))))
    end = float(t[-1]["revolutions"])
    w = [r for r in t if float(r["revolutions"]) > end - 1.0 + 1e-9]
    np_ = [float(r["Np"]) * s["reynolds"] for r in w]
    share = sum(float(r["pressure"]) for r in w) / sum(float(r["torque"]) for r in w)
    steps_rev = round(1.0 / s["dt"])
    d_imp = 1.0 / 3.0
    ring = os.path.join(d, "ring.csv")
    band = ""
    if os.path.exists(ring):
        g = list(csv.DictReader(open(ring)))
        last = [r for r in g if float(r["revolutions"]) > float(g[-1]["revolutions"]) - 1.0 + 1e-9]

        def cnt(k, u):
            mean = sum(int(r[k]) for r in last) / len(last)
            return f"{g[0][k]} → {g[min(3, len(g) - 1)][k]} → {mean:.0f} of {float(g[0][u]):.0f}"
        band = cnt("band", "uniform")
        if "band_wide" in g[0]:
            band += "; grown by l0: " + cnt("band_wide", "uniform_wide")
    bal = ""
    bp = os.path.join(d, "torque_balance.json")
    if os.path.exists(bp):
        b = json.load(open(bp))
        bal = f"{b['tank'] / b['impeller_drive']:.2f}"
    print(f"| {s['particles']} | {s['spacing'] / d_imp:.3f} | {steps_rev} | {s['revolutions']:.2f}"
          f"{', steady' if s['steady'] else ', not steady'} | {sum(np_) / len(np_):.1f} ({min(np_):.1f}–{max(np_):.1f}) | "
          f"{100 * share:.1f} % | {s['seconds_per_step']:.2f} | {s['pressure_iterations']:.1f} / {100 * s['pressure_share']:.0f} % | "
          f"{s['viscous_iterations']:.1f} / {100 * s['viscous_share']:.0f} % | {band} | {bal} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for d in sys.argv[1:]:
        row(d)
