#!/usr/bin/python3
"""Session 13 (docs/tank.md): the frozen-rotor Np Re against 1 - theta at each size, and its fits.

    tank_theta_slope.py OUT_PREFIX [RUN_DIR...]

RUN_DIR: frozen-rotor runs (quasi_static.csv + summary.json) at 0 deg with theta < 1 and no
epsilon stabilisation; without any, the sessions 10-14 theta runs listed in RUNS below. Runs are
grouped by size (their l0). Per size, over the converged runs (summary.json `steady`) and those
stopped by max_steps within NEAR of the residual tolerance (marked in the text):
  - the least-squares line Np Re = a + b log10(1 - theta) (b: the change per decade of 1 - theta,
    negative when the value rises as theta -> 1) and the slope between neighbouring thetas;
  - Np Re = a + c (1 - theta)^q: q scanned on a grid, (a, c) by least squares at each q; the q of
    the smallest residual, its a (the theta -> 1 limit if q > 0), and a at q = 0.25 / 0.5 / 1 to
    show how much the limit depends on q. With three points the fit has no degree of freedom left.
Writes OUT_PREFIX.csv (the points), OUT_PREFIX.txt (the fits) and OUT_PREFIX.png (left: Np Re
against 1 - theta, one line per size, the log fits dashed; right: against the stabilisation's
coefficient (1 - theta) dt / rho = 1.6 (1 - theta) l0^2 / mu, in units of mu: (1 - theta) l0^2).
"""
import csv
import json
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tank_session12_theta import read  # noqa: E402  (one run's Np Re, theta, l0, steady)

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

T = "bench/results/tank/"
RUNS = [T + d for d in (
    "session12_anderson_theta090_p8500", "session12_anderson_theta097_p8500", "session13_theta098_p8500",
    "session12_anderson_theta099_p8500", "session12_anderson_theta0995_p8500", "session13_theta0995_p8500_steps250",
    "session13_theta0999_p8500",
    "session10_theta_p30000_090", "session12_anderson_theta097_p30000", "session12_anderson_theta099_p30000",
    "session13_theta0995_p30000",
    "session11_theta_p120000_090", "session13_theta097_p120000", "session12_anderson_theta099_p120000",
    "session13_theta0995_p120000",
    "session11_theta_p200000_090", "session13_theta097_p200000", "session12_anderson_theta099_p200000",
    "session14_theta0995_p200000")]
# A converged value's uncertainty: the stop rule (residual 1e-4, the cylinders' torque flat to 2e-3
# over 10 steps) leaves them within ~0.1 of the fixed point (1.2e5, theta 0.99: < 0.02 over the last 10
# steps). The two cylinders differ by up to 1, but with the same sign at every theta: not a scatter here.
SIGMA = 0.1
# A run stopped by max_steps with its residual this close to the tolerance 1e-4 is fitted too (8.5e3 at
# theta 0.995: 1.25e-4 at step 250, its value within 0.05 over the last 90 steps); it is marked.
NEAR = 1.5e-4
# q < 0: the value grows faster than log(1/(1 - theta)) as theta -> 1 (no limit); q -> 0 is the log
# form (no limit either); q > 0: a limit a. |q| < 0.01 is left out (a and c both diverge there).
Q_GRID = np.concatenate([np.arange(-1.0, -0.0099, 0.01), np.arange(0.01, 1.0, 0.01), np.arange(1.0, 3.001, 0.02)])


def load(d):
    r = read(d)
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    r["particles"] = s["particles"]
    r["depth"] = ""  # summary.json does not carry the depth: the run's scene.toml (default 20)
    if s.get("acceleration") == "anderson":
        r["depth"] = 20
        with open(os.path.join(d, "scene.toml")) as f:
            m = re.search(r"^anderson_depth\s*=\s*(\d+)", f.read(), re.M)
        if m:
            r["depth"] = int(m.group(1))
    return r


def usable(r):
    """Converged, or stopped by max_steps within NEAR of the residual tolerance (then marked)."""
    return r["steady"] or r["residual"] <= NEAR


def log_fit(x, y):
    """a, b, rms of y = a + b log10(x)."""
    A = np.column_stack([np.ones_like(x), np.log10(x)])
    (a, b), *_ = np.linalg.lstsq(A, y, rcond=None)
    return a, b, float(np.sqrt(np.mean((A @ [a, b] - y) ** 2)))


def power_fit(x, y, q):
    """a, c, rms of y = a + c x^q."""
    A = np.column_stack([np.ones_like(x), x ** q])
    (a, c), *_ = np.linalg.lstsq(A, y, rcond=None)
    return a, c, float(np.sqrt(np.mean((A @ [a, c] - y) ** 2)))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out, dirs = sys.argv[1], sys.argv[2:] or [d for d in RUNS if os.path.exists(os.path.join(d, "summary.json"))]
    runs = [load(d) for d in dirs]
    bad = [r["dir"] for r in runs if r.get("eps", 0.0) != 0.0 or r.get("keep", 1.0) >= 1.0]
    if bad:
        sys.exit("tank_theta_slope.py: not a theta < 1 run without epsilon: " + ", ".join(bad))
    sizes = {}
    for r in runs:
        sizes.setdefault(round(r["spacing"], 6), []).append(r)
    with open(out + ".csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["particles", "spacing", "pressure_keep", "one_minus_theta", "anderson_depth", "steps",
                    "residual", "converged", "np_re", "dir"])
        for l0 in sorted(sizes, reverse=True):
            for r in sorted(sizes[l0], key=lambda r: r["keep"]):
                w.writerow([r["particles"], f"{l0:.6g}", r["keep"], f"{1 - r['keep']:.4g}", r["depth"], r["steps"],
                            f"{r['residual']:.3g}", r["steady"], f"{r['np_re']:.3f}", r["dir"]])
    lines, fits = [], {}
    for l0 in sorted(sizes, reverse=True):
        rs = sorted(sizes[l0], key=lambda r: r["keep"])
        # one value per theta: the converged run, else the one with the smaller residual
        by = {}
        for r in filter(usable, rs):
            if r["keep"] not in by or (not by[r["keep"]]["steady"] and r["residual"] < by[r["keep"]]["residual"]):
                by[r["keep"]] = r
        ok = [by[k] for k in sorted(by)]
        x = np.array([1 - r["keep"] for r in ok])
        y = np.array([r["np_re"] for r in ok])
        n = ok[0]["particles"] if ok else rs[0]["particles"]
        lines.append(f"size {n} liquid particles, l0 = {l0:.5f} m: " + ", ".join(
            f"1-theta {1 - r['keep']:.3g}: {r['np_re']:.2f}" + (
                "" if r["steady"] else f" (NOT converged: residual {r['residual']:.2g} at step {r['steps']}"
                + (", within NEAR: fitted)" if usable(r) else ")")) for r in rs))
        if len(ok) < 2:
            lines.append("  fewer than two converged thetas: no fit")
            continue
        a, b, rms = log_fit(x, y)
        fits[l0] = (a, b)
        lines.append(f"  log fit over {len(ok)} converged or near: Np Re = {a:.2f} + ({b:.2f}) log10(1 - theta), rms {rms:.2f}"
                     f" -> {-b:+.2f} per decade of 1 - theta towards 1")
        for r0, r1 in zip(ok, ok[1:]):
            dec = math.log10((1 - r0["keep"]) / (1 - r1["keep"]))
            lines.append(f"  1-theta {1 - r0['keep']:.3g} -> {1 - r1['keep']:.3g}: {r1['np_re'] - r0['np_re']:+.2f}"
                         f" ({(r1['np_re'] - r0['np_re']) / dec:+.2f} per decade)")
        if len(ok) >= 3:
            scan = [power_fit(x, y, q) + (q,) for q in Q_GRID]
            best = min(scan, key=lambda t: t[2])
            dof = len(ok) - 3
            lines.append(f"  power fit a + c (1-theta)^q ({dof} degree(s) of freedom): best q {best[3]:.2f}, "
                         f"a = {best[0]:.2f}, c = {best[1]:.2f}, rms {best[2]:.3f}; log fit rms {rms:.3f}")
            if dof >= 1:
                # a(q) falls as q grows (c < 0): the largest q that fits gives the lowest limit the data allow
                near = [t for t in scan if t[2] <= SIGMA]
                top = max(near, key=lambda t: t[3]) if near else None
                lines.append(f"    q with rms <= {SIGMA} (a value's uncertainty): " + (
                    f"{min(t[3] for t in near):.2f} .. {top[3]:.2f}" + (
                        f"; a limit, if any, at or above a = {top[0]:.2f} (q = {top[3]:.2f})" if top[3] > 0 else
                        "; none with q > 0: no limit") if near else "none"))
            else:
                lines.append("    three points: some q passes through them exactly; a is set by the q assumed")
            lines.append("    a at fixed q: " + ", ".join(
                f"q {q}: {power_fit(x, y, q)[0]:.2f} (rms {power_fit(x, y, q)[2]:.2f})" for q in (0.25, 0.5, 1.0)))
    text = "\n".join(lines)
    with open(out + ".txt", "w") as f:
        f.write(text + "\n")
    print(text)

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11.5, 4.4))
    for l0 in sorted(sizes, reverse=True):
        rs = sorted(sizes[l0], key=lambda r: -r["keep"])
        lab = f"{rs[0]['particles']} particles (l0 {l0:.4f} m)"
        ok = [r for r in rs if usable(r)]
        line, = a1.plot([1 - r["keep"] for r in ok], [r["np_re"] for r in ok], "o-", label=lab)
        a2.plot([(1 - r["keep"]) * l0 * l0 for r in ok], [r["np_re"] for r in ok], "o-", color=line.get_color(),
                label=lab)
        for r in rs:
            if not usable(r):
                for ax, xv in ((a1, 1 - r["keep"]), (a2, (1 - r["keep"]) * l0 * l0)):
                    ax.plot([xv], [r["np_re"]], "x", color=line.get_color(), ms=8)
                    ax.annotate(f"not converged ({r['steps']} steps)", (xv, r["np_re"]), fontsize=7)
        if l0 in fits:
            xs = np.logspace(math.log10(min(1 - r["keep"] for r in ok)), -1, 20)
            a1.plot(xs, fits[l0][0] + fits[l0][1] * np.log10(xs), "--", lw=0.8, color=line.get_color())
    for ax in (a1, a2):
        ax.set_xscale("log")
        ax.invert_xaxis()
        ax.axhline(70.0, color="k", lw=0.8, ls="--")
        ax.axhline(63.0, color="gray", lw=0.8, ls=":")
        ax.set_ylabel("Np Re, control cylinders (0 deg)")
    a1.set_xlabel("1 - theta  (dashed: a + b log10(1 - theta) per size)")
    a1.set_title("frozen rotor, Anderson; Kp = 70 (dashed), -10 % (dotted)", fontsize=9)
    a1.legend(fontsize=7, loc="lower right")
    a2.set_xlabel("(1 - theta) l0^2 (m^2) = the stabilisation's coefficient x mu / 1.6")
    a2.set_title("against the stabilisation's coefficient", fontsize=9)
    fig.tight_layout()
    fig.savefig(out + ".png", dpi=110)
    print(f"wrote {out}.csv, {out}.txt, {out}.png")


if __name__ == "__main__":
    main()
