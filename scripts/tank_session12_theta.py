#!/usr/bin/python3
"""Session 12 (docs/tank.md): the frozen march's Np Re against the damping a step and against l0.

    tank_session12_theta.py OUT_PREFIX  SWEEP_DIR... -- THETA09_DIR... -- THETA099_DIR...

SWEEP_DIR: runs at one size with different stabilisations (their summary.json says which);
THETA09_DIR / THETA099_DIR: the size series at theta = 0.9 and 0.99, coarsest first. Each value is
the mean of the two control cylinders' Np Re at the run's last step (summary.json `np_re`, or the
last row of quasi_static.csv for a run still going). Writes OUT_PREFIX.csv and OUT_PREFIX.png
(left: Np Re against 1 - damping at the sweep's size; right: Np Re against l0 for both thetas).
"""
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NP_PER_NM = 2 * math.pi / (1000.0 * (1.0 / 3.0) ** 5)  # default scene: rho 1000, N 1, D 1/3, Re 1


def read(d):
    with open(os.path.join(d, "quasi_static.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    last = rows[-1]
    r = {"dir": d, "steps": int(last["step"]), "residual": float(last["residual"]),
         "np_re": 0.5 * (float(last["control_torque_1"]) + float(last["control_torque_2"])) * NP_PER_NM}
    summary = os.path.join(d, "summary.json")
    if os.path.exists(summary):
        with open(summary) as f:
            s = json.load(f)
        r.update(np_re=s["np_re"], spacing=s["spacing"], steady=s.get("steady", False),
                 keep=s.get("pressure_keep", 1.0), eps=s.get("stabilisation", 0.0),
                 form=s.get("stabilisation_form", "laplacian"))
    elif os.path.exists(os.path.join(d, "stderr.log")):  # a run still going: l0 from its first lines
        with open(os.path.join(d, "stderr.log")) as f:
            m = re.search(r"liquid particles \(l0 ([0-9.eE+-]+) m\)", f.read())
        if m:
            r["spacing"] = float(m.group(1))
    # 1 - the damping a step: 1 - theta, or epsilon (l0^2/nu) / dt = epsilon / 1.6 at dt = 1.6 l0^2/nu
    r["weakness"] = (1.0 - r.get("keep", 1.0)) + r.get("eps", 0.0) / 1.6
    return r


def main():
    args = sys.argv[1:]
    if len(args) < 3 or args.count("--") != 2:
        sys.exit(__doc__)
    out = args[0]
    i, j = args.index("--"), len(args) - 1 - args[::-1].index("--")
    sweep, th09, th099 = [read(d) for d in args[1:i]], [read(d) for d in args[i + 1:j]], [read(d) for d in args[j + 1:]]
    with open(out + ".csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["series", "dir", "spacing", "pressure_keep", "stabilisation", "one_minus_damping", "steps",
                    "residual", "converged", "np_re"])
        for name, runs in (("sweep", sweep), ("theta_0.9", th09), ("theta_0.99", th099)):
            for r in runs:
                w.writerow([name, r["dir"], r.get("spacing", ""), r.get("keep", ""), r.get("eps", ""),
                            f"{r['weakness']:.5g}", r["steps"], f"{r['residual']:.3g}", r.get("steady", False),
                            f"{r['np_re']:.3f}"])
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for form, mark in (("laplacian", "o"), ("difference", "s")):
        pts = sorted((r["weakness"], r["np_re"], r.get("steady", False)) for r in sweep
                     if (r.get("eps", 0.0) > 0) == (form == "difference"))
        if pts:
            a.plot([p[0] for p in pts], [p[1] for p in pts], mark + "-",
                   label="theta < 1" if form == "laplacian" else "epsilon (L - D G) p")
            for x, y, ok in pts:
                if not ok:
                    a.annotate("not converged", (x, y), fontsize=7)
    a.set_xscale("log")
    a.invert_xaxis()
    a.axhline(70.0, color="k", lw=0.8, ls="--", label="Kp = 70")
    a.axhline(63.0, color="gray", lw=0.8, ls=":", label="Kp - 10 %")
    a.set_xlabel("1 - damping a step (1 - theta, or epsilon / 1.6)")
    a.set_ylabel("Np Re, control cylinders")
    a.set_title("8.5e3 particles, Anderson depth 20")
    a.legend(fontsize=8)
    for runs, label in ((th09, "theta = 0.9"), (th099, "theta = 0.99, Anderson")):
        b.plot([r["spacing"] for r in runs], [r["np_re"] for r in runs], "o-", label=label)
        for r in runs:
            if not r.get("steady", False):
                b.annotate(f"step {r['steps']}, not converged", (r["spacing"], r["np_re"]), fontsize=7)
    b.axhline(70.0, color="k", lw=0.8, ls="--", label="Kp = 70")
    b.axhline(63.0, color="gray", lw=0.8, ls=":", label="Kp - 10 %")
    b.set_xlim(left=0.0)
    b.set_xlabel("l0 (m)")
    b.set_ylabel("Np Re, control cylinders")
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out + ".png", dpi=110)
    print(f"wrote {out}.csv, {out}.png")


if __name__ == "__main__":
    main()
