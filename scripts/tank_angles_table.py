#!/usr/bin/env python3
"""The frozen-rotor Np Re per impeller angle and the period mean (issue 10, session 12).

Reads each run directory's summary.json (`pamg-mps tank --quasi-static`, quasi_static.angles
angles over the 30 degree blade-baffle period) and writes one CSV row per angle: the steps, the
residual and why it stopped, Np Re through each control cylinder and their mean, and the
difference from the first angle (0 deg); then a row per run with the period mean. Also prints
the table as text.

    /usr/bin/python3 scripts/tank_angles_table.py OUT.csv DIR...
"""
import csv
import json
import math
import os
import sys


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, dirs = sys.argv[1], sys.argv[2:]
    rows, lines = [], []
    for d in dirs:
        with open(os.path.join(d, "summary.json")) as f:
            j = json.load(f)
        # Np Re per N m of torque: 2 pi N / (rho N^3 D^5) Re; the run's own ratio of np_re to torque.
        per = j["np_re"] / j["torque"]
        first = None
        for a in j["angles"]:
            c = [t * per for t in a["control_torque"]]
            mean = 0.5 * (c[0] + c[1])
            first = mean if first is None else first
            rows.append({"run": os.path.basename(os.path.normpath(d)), "liquid_particles": j["particles"],
                         "angle_deg": round(a["angle_deg"], 6), "steps": a["steps"], "steady": a["steady"],
                         "residual": a["residual"], "np_re_control_1": c[0], "np_re_control_2": c[1],
                         "np_re_mean": mean, "vs_first_angle": mean / first - 1.0,
                         "np_re_wall": a["power_number"] * j["reynolds"]})
            lines.append(f"{rows[-1]['run']:36s} {a['angle_deg']:5.1f} deg  {a['steps']:4d} steps  residual "
                         f"{a['residual']:.2e}  Np Re {c[0]:6.2f} / {c[1]:6.2f}  mean {mean:6.2f}  "
                         f"({100 * (mean / first - 1):+.2f} % of 0 deg)")
        period = j["np_re"]
        rows.append({"run": os.path.basename(os.path.normpath(d)), "liquid_particles": j["particles"],
                     "angle_deg": "period mean", "steps": j["steps"], "steady": j["steady"], "residual": "",
                     "np_re_control_1": j["np_re_control"][0], "np_re_control_2": j["np_re_control"][1],
                     "np_re_mean": period, "vs_first_angle": period / first - 1.0, "np_re_wall": j["np_re_wall"]})
        lines.append(f"{rows[-1]['run']:36s} period mean over {len(j['angles'])} angles: Np Re {period:.2f} "
                     f"({100 * (period / first - 1):+.2f} % of 0 deg), {j['steps']} steps, steady {j['steady']}")
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) and math.isfinite(v) else v) for k, v in r.items()})
    print("\n".join(lines))


if __name__ == "__main__":
    main()
