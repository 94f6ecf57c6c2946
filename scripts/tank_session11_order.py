#!/usr/bin/python3
"""Session 11 (docs/tank.md): Np Re of the frozen march at theta = 0.9 over three sizes, its
order in l0 and a Richardson estimate, from each run's quasi_static.csv (first angle only).

    tank_session11_order.py OUT_PREFIX DIR [DIR ...]      (coarsest first)

Each size's value is the mean of the two control cylinders' Np Re. A run that stopped before its
fixed point is extrapolated along its own march: the slowest mode makes the torque change
geometrically, T_n = T* - C g^n, so three values k steps apart give Aitken's
T* = T_n - (T_n - T_{n-k})^2 / ((T_n - T_{n-k}) - (T_{n-k} - T_{n-2k})). Its uncertainty is taken
as the spread of that estimate over the last windows (k = 5, windows ending 10 steps apart), and
is checked on the converged runs (printed: the estimate at step 30-60 against the end).
Writes OUT_PREFIX.csv (one row per size) and OUT_PREFIX.png (Np Re against the step and
against l0, with the fitted order).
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
K = 5  # Aitken's spacing in steps


def read_run(d):
    with open(os.path.join(d, "quasi_static.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    rows = [r for r in rows if r["angle_deg"] == rows[0]["angle_deg"]]
    npre = [0.5 * (float(r["control_torque_1"]) + float(r["control_torque_2"])) * NP_PER_NM for r in rows]
    run = {"dir": d, "npre": npre, "rows": rows, "steps": len(rows)}
    summary = os.path.join(d, "summary.json")
    if os.path.exists(summary):
        with open(summary) as f:
            j = json.load(f)
        run.update(particles=j["particles"], l0=j["spacing"], steady=j["steady"], summary=j)
    else:  # stopped before its summary: particles and l0 from the progress lines
        with open(os.path.join(d, "stderr.log")) as f:
            m = re.search(r"(\d+) liquid particles \(l0 ([0-9.eE+-]+) m\)", f.read())
        run.update(particles=int(m.group(1)), l0=float(m.group(2)), steady=False, summary=None)
    return run


def aitken(v, n, k=K):
    a, b, c = v[n - 1 - 2 * k], v[n - 1 - k], v[n - 1]
    d2 = (c - b) - (b - a)
    return c - (c - b) ** 2 / d2 if d2 != 0 else c


def value(run):
    """The size's Np Re and its uncertainty: the last value if steady, else Aitken's."""
    v, n = run["npre"], run["steps"]
    if run["steady"]:  # what is left of the slowest mode, or the last 10 steps' change
        left = abs(aitken(v, n) - v[-1]) if n > 2 * K else 0.0
        return v[-1], max(left, abs(v[-1] - v[-11])) if n > 10 else float("nan")
    est = [aitken(v, m) for m in (n, n - 10, n - 20) if m > 2 * K]
    return est[0], max(abs(e - est[0]) for e in est[1:]) if len(est) > 1 else abs(est[0] - v[-1])


def order_fit(h, f):
    """f_i = f* - C h_i^p through three points: p by bisection on the ratio of differences."""
    ratio = (f[1] - f[0]) / (f[2] - f[1])

    def g(p):
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - ratio

    lo, hi = 0.05, 8.0
    if g(lo) * g(hi) > 0:
        return float("nan"), float("nan")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if g(lo) * g(mid) > 0 else (lo, mid)
    p = 0.5 * (lo + hi)
    c = (f[2] - f[1]) / (h[1] ** p - h[2] ** p)
    return p, f[2] + c * h[2] ** p


def richardson(h, f, p):
    """From the two finest sizes at a given order p."""
    r = (h[-2] / h[-1]) ** p
    return f[-1] + (f[-1] - f[-2]) / (r - 1)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    prefix, runs = sys.argv[1], [read_run(d) for d in sys.argv[2:]]
    for r in runs:
        if r["steady"]:  # the extrapolation's own check, on a run that reached its fixed point
            v = r["npre"]
            checks = ", ".join(f"step {m}: {(aitken(v, m) - v[-1]) / v[-1]:+.1e} (raw {(v[m - 1] - v[-1]) / v[-1]:+.1e})"
                               for m in (30, 40, 60) if m <= len(v))
            print(f"{r['particles']}: Aitken against the end, {checks}")
    vals = [value(r) for r in runs]
    h = [r["l0"] for r in runs]
    f = [v for v, _ in vals]
    with open(prefix + ".csv", "w", newline="") as out:
        w = csv.writer(out)
        w.writerow(["particles", "l0", "steps", "steady", "np_re_last", "np_re", "np_re_uncertainty", "growth_last",
                    "residual_last"])
        for r, (v, u) in zip(runs, vals):
            last = r["rows"][-1]
            w.writerow([r["particles"], f"{r['l0']:.6g}", r["steps"], int(r["steady"]), f"{r['npre'][-1]:.5f}",
                        f"{v:.5f}", f"{u:.2g}", last["growth"], last["residual"]])
            print(f"{r['particles']} particles, l0 {r['l0']:.5g} m, {r['steps']} steps, "
                  f"{'steady' if r['steady'] else 'NOT steady'}: last {r['npre'][-1]:.3f}, value {v:.3f} +- {u:.2g}, "
                  f"growth {float(last['growth']):.4f}, residual {float(last['residual']):.3g}")
    lines = []
    if len(runs) >= 3:
        p, fstar = order_fit(h[-3:], f[-3:])
        lines.append(f"three-size fit: order p = {p:.3f}, Np Re(l0 -> 0) = {fstar:.3f}")
        # The finest value's uncertainty carried through the fit.
        u = vals[-1][1]
        for s in (-1, 1):
            ps, fs = order_fit(h[-3:], f[-3:-1] + [f[-1] + s * u])
            lines.append(f"  finest {s * u:+.2g}: p = {ps:.3f}, Np Re(l0 -> 0) = {fs:.3f}")
    for p in (1, 2):
        lines.append(f"Richardson from the two finest at p = {p}: {richardson(h, f, p):.3f}")
    per_cylinder = {}
    if len(runs) >= 3:  # each control cylinder on its own: the spread between the two routes
        for c in ("control_torque_1", "control_torque_2"):
            fc = [value(dict(r, npre=[float(x[c]) * NP_PER_NM for x in r["rows"]]))[0] for r in runs]
            per_cylinder[c] = fc
            pc, sc = order_fit(h[-3:], fc[-3:])
            lines.append(f"{c}: values {', '.join(f'{x:.3f}' for x in fc)}; p = {pc:.3f}, Np Re(l0 -> 0) = {sc:.3f}; "
                         f"Richardson p = 1: {richardson(h, fc, 1):.3f}, p = 2: {richardson(h, fc, 2):.3f}")
    p, fstar = order_fit(h[-3:], f[-3:]) if len(runs) >= 3 else (float("nan"), float("nan"))
    print("\n".join(lines))
    with open(prefix + ".txt", "w") as out:
        out.write("\n".join(lines) + "\n")

    fig, (an, ah) = plt.subplots(1, 2, figsize=(11, 4))
    for r in runs:
        an.plot(range(1, r["steps"] + 1), r["npre"], label=f"{r['particles']} particles")
    for r, (v, _) in zip(runs, vals):
        if not r["steady"]:
            an.axhline(v, color="gray", ls=":", lw=0.8, label=f"{r['particles']}: extrapolated {v:.1f}")
    an.axhline(70.0, color="k", lw=0.8, ls="--", label="Kp = 70")
    an.set_xlabel("pseudo-time step")
    an.set_ylabel("Np Re (mean of the control cylinders)")
    an.set_ylim(30, 80)
    ah.errorbar(h, f, yerr=[u for _, u in vals], fmt="o", label="theta = 0.9, mean of the cylinders")
    for (c, fc), m in zip(per_cylinder.items(), ("x", "+")):
        ah.plot(h, fc, m, color="gray", label=c.replace("control_torque_", "cylinder "))
    if len(runs) >= 3 and math.isfinite(p):
        xs = [h[-1] * i / 50.0 for i in range(0, 51)] + h[-3:]
        xs = sorted(set(xs + [h[0]]))
        c = (f[-1] - fstar) / -(h[-1] ** p)
        ah.plot(xs, [fstar - c * x ** p for x in xs], "-", lw=0.8, label=f"fit p = {p:.2f}")
    ah.axhline(70.0, color="k", lw=0.8, ls="--", label="Kp = 70")
    ah.set_xlim(0, 1.05 * max(h))
    ah.set_xlabel("l0 (m)")
    ah.set_ylabel("Np Re")
    for a in (an, ah):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=110)


if __name__ == "__main__":
    main()
