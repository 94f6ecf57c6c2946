#!/usr/bin/python3
"""Chart of the tank's size study (docs/history/tank-log.md, "The 2×10⁵ study") from the CSV of
scripts/tank_study_table.py: CPU and wall seconds per step against the liquid particles, log-log,
with a line through the smallest size's CPU time of slope 1 (linear scaling); beside it the
pressure and viscous solves' shares of the step and PA-AMG's setup share of each solve.

usage: tank_study_plot.py STUDY.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[1])))
    if not rows:
        raise SystemExit(f"{sys.argv[1]}: no rows")
    n = [float(r["particles"]) for r in rows]
    col = lambda k: [float(r[k]) if r.get(k) else float("nan") for r in rows]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    cpu, wall = col("cpu_seconds_per_step"), col("wall_seconds_per_step")
    a.loglog(n, cpu, "o-", label="CPU s per step (2 threads)")
    a.loglog(n, wall, "s--", label="wall s per step (shared machine)")
    a.loglog([n[0], n[-1]], [cpu[0], cpu[0] * n[-1] / n[0]], "k:", label="linear scaling from the smallest")
    for x, y, r in zip(n, cpu, rows):  # a run that stopped on an error: its steps before it
        if r.get("status", "completed") != "completed":
            a.annotate(f"{r['steps']} steps, then\n{r['status'][:40]}...", (x, y), fontsize=6,
                       xytext=(-150, -30), textcoords="offset points", arrowprops={"arrowstyle": "->"})
    a.set_xlabel("liquid particles")
    a.set_ylabel("seconds per step")
    a.set_title("moving run, time per step")
    a.grid(True, which="both", alpha=0.3)
    a.legend(fontsize=8)
    b.semilogx(n, col("pressure_share"), "o-", label="pressure solve / step (run)")
    b.semilogx(n, col("viscous_share"), "s-", label="viscous solves / step (run)")
    b.semilogx(n, col("setup_share_pressure"), "o:", label="PA-AMG setup / PPE solve (dumped step, 1 thread)")
    b.semilogx(n, col("setup_share_viscous"), "s:", label="PA-AMG setup / viscous solves (1 setup + 3 solves)")
    b.set_ylim(0, 1)
    b.set_xlabel("liquid particles")
    b.set_ylabel("share")
    b.set_title("where the time goes")
    b.grid(True, which="both", alpha=0.3)
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
