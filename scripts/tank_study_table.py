#!/usr/bin/python3
"""The tank's size-study table (docs/history/tank-log.md, "The 2×10⁵ study") from the runs of
scripts/tank_study_run.py and, per size, the solver comparison CSV of scripts/tank_compare_solvers.py.

usage: tank_study_table.py STUDY_DIR [--solvers DIR] [--csv OUT.csv]

STUDY_DIR/pN/ holds summary.json, steps.csv, time.txt and torque.csv of one size. --solvers DIR
holds pN.csv or pN_*.csv (tank_compare_solvers.py on that size's dumped step; the first in name
order is used): the rows and nonzeros of the
systems and PA-AMG's setup and solve seconds on them (1 thread, x0 = 0).

Per-step CPU and wall seconds are the differences of steps.csv between step 1 and the last step
the sampler saw (step 1 carries the start-up); the mean wall of all steps (summary.json's
seconds_per_step, which excludes the start-up) is given beside. A run that failed has no
summary.json: its particles come from its stderr.txt, its status is the error, its iterations and
shares are blank. Shares and iterations are
summary.json's (the run's own timers, 2 threads). setup_share_* is PA-AMG's setup over its
setup + solve on the dumped system; the viscous one counts one setup and three solves, as the
run does (one setup serves the three no-slip components). µs per particle-step is CPU time.
Np·Re is the last step's and the mean over the steps: NOT converged (a few steps from rest).
"""
import argparse
import csv
import glob
import json
import os
import re


def per_size(d, solvers):
    err = open(os.path.join(d, "stderr.txt")).read() if os.path.exists(os.path.join(d, "stderr.txt")) else ""
    if os.path.exists(os.path.join(d, "summary.json")):
        s, status = json.load(open(os.path.join(d, "summary.json"))), "completed"
    else:  # the run failed: no summary.json; what its stderr says, the solves' numbers left blank
        m = re.search(r"tank: (\d+) liquid particles.*dt ([0-9.e+-]+) s", err)
        fail = [l for l in err.splitlines() if l.startswith("pamg-mps:")]
        s = {"particles": int(m.group(1)), "dt": float(m.group(2)), "reynolds": 1.0, "threads": "",
             "seconds_per_step": float("nan"), "pressure_iterations": float("nan"), "pressure_share": float("nan"),
             "viscous_iterations": float("nan"), "viscous_share": float("nan")}
        status = "failed: " + (fail[-1][len("pamg-mps: "):] if fail else "no summary.json")
    st = [r for r in csv.DictReader(open(os.path.join(d, "steps.csv"))) if r.get("after_exit", "0") == "0"]
    first, last = st[0], st[-1]
    k = int(last["step"]) - int(first["step"])
    cpu = (float(last["cpu_seconds"]) - float(first["cpu_seconds"])) / k
    wall = (float(last["wall_seconds"]) - float(first["wall_seconds"])) / k
    load = sum(float(r["load"]) for r in st) / len(st)
    t = dict(l.strip().rsplit(": ", 1) for l in open(os.path.join(d, "time.txt")) if ": " in l)
    tq = list(csv.DictReader(open(os.path.join(d, "torque.csv"))))
    npre = [float(r["Np"]) * s["reynolds"] for r in tq]
    s.setdefault("steps", len(tq))
    row = {"requested": int(re.search(r"p(\d+)$", d.rstrip("/")).group(1)), "particles": s["particles"],
           "status": status, "steps": s["steps"], "steps_per_revolution": round(1.0 / s["dt"]), "threads": s["threads"],
           "cpu_seconds_per_step": round(cpu, 3), "wall_seconds_per_step": round(wall, 3),
           "wall_seconds_per_step_all": round(s["seconds_per_step"], 3), "cpu_over_wall": round(cpu / wall, 3),
           "load": round(load, 1),
           "us_per_particle_step": round(cpu / s["particles"] * 1e6, 2),
           "pressure_iterations": round(s["pressure_iterations"], 2), "pressure_share": round(s["pressure_share"], 3),
           "viscous_iterations": round(s["viscous_iterations"], 2), "viscous_share": round(s["viscous_share"], 3),
           "peak_rss_mb": round(int(t["Maximum resident set size (kbytes)"]) / 1024.0),
           "np_re_last": round(npre[-1], 2), "np_re_mean": round(sum(npre) / len(npre), 2)}
    f = sorted(glob.glob(os.path.join(solvers, f"p{row['requested']}.csv")) +
               glob.glob(os.path.join(solvers, f"p{row['requested']}_*.csv"))) if solvers else []
    if f:
        c = [r for r in csv.DictReader(open(f[0])) if r["precond"] == "pa-amg"]
        p = next(r for r in c if r["system"] == "pressure")
        v = next(r for r in c if r["system"].startswith("viscous"))
        sh = lambda r, solves: float(r["setup_seconds"]) / (float(r["setup_seconds"]) + solves * float(r["solve_seconds"]))
        row.update({"rows": int(p["rows"]), "nnz_pressure": int(p["nnz"]), "nnz_viscous": int(v["nnz"]),
                    "setup_share_pressure": round(sh(p, 1), 3), "setup_share_viscous": round(sh(v, 3), 3)})
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("study")
    ap.add_argument("--solvers", default=None)
    ap.add_argument("--csv", default=None)
    a = ap.parse_args()
    dirs = sorted(glob.glob(os.path.join(a.study, "p*")), key=lambda d: int(re.search(r"p(\d+)$", d).group(1)))
    rows = [per_size(d, a.solvers) for d in dirs if os.path.exists(os.path.join(d, "steps.csv"))]
    if not rows:
        raise SystemExit(f"{a.study}: no pN/steps.csv (run scripts/tank_study_run.py)")
    keys = list(dict.fromkeys(k for r in rows for k in r))
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(rows)
    g = lambda r, k: r.get(k, "")
    print("| particles | rows / nonzeros (PPE; viscous) | steps | CPU s/step | wall s/step (CPU/wall) | µs per particle-step | "
          "PPE its / share | viscous its / share | PA-AMG setup share: PPE / viscous | peak memory | Np·Re, last step (not converged) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        nz = f"{g(r, 'rows')} / {g(r, 'nnz_pressure')}; {g(r, 'nnz_viscous')}" if "rows" in r else ""
        su = f"{g(r, 'setup_share_pressure')} / {g(r, 'setup_share_viscous')}" if "rows" in r else ""
        print(f"| {r['particles']} | {nz} | {r['steps']} | {r['cpu_seconds_per_step']} | {r['wall_seconds_per_step']} "
              f"({r['cpu_over_wall']}) | {r['us_per_particle_step']} | {r['pressure_iterations']} / {r['pressure_share']} | "
              f"{r['viscous_iterations']} / {r['viscous_share']} | {su} | {r['peak_rss_mb']} MB | {r['np_re_last']} |")


if __name__ == "__main__":
    main()
