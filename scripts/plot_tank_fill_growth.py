#!/usr/bin/python3
"""Session 10 (docs/history/tank-log.md, "Session 10: the fill over the disk"): the frozen march's
growth factor and control-cylinder Np Re against the step, for the lattice and the wall-conforming
fill, from each run's quasi_static.csv (first angle only).

    plot_tank_fill_growth.py PNG LABEL=DIR [LABEL=DIR ...]
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NP_PER_NM = 2 * math.pi / (1000.0 * (1.0 / 3.0) ** 5)  # default scene: rho 1000, N 1, D 1/3, Re 1


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    fig, (ag, an) = plt.subplots(1, 2, figsize=(11, 4))
    for arg in sys.argv[2:]:
        label, d = arg.split("=", 1)
        with open(os.path.join(d, "quasi_static.csv"), newline="") as f:
            rows = [r for r in csv.DictReader(f)]
        rows = [r for r in rows if r["angle_deg"] == rows[0]["angle_deg"]]
        step = [int(r["step"]) for r in rows]
        ag.plot(step[1:], [float(r["growth"]) for r in rows[1:]], label=label)
        an.plot(step, [float(r["control_torque_1"]) * NP_PER_NM for r in rows], label=label)
    ag.axhline(1.0, color="k", lw=0.8)
    ag.set_ylim(0.8, 1.02)
    ag.set_xlabel("pseudo-time step")
    ag.set_ylabel("growth |du_n| / |du_n-1|")
    an.axhline(70.0, color="k", lw=0.8, ls="--", label="Kp = 70")
    an.set_xlabel("pseudo-time step")
    an.set_ylabel("Np Re through r = 0.26 m")
    for a in (ag, an):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=110)


if __name__ == "__main__":
    main()
