#!/usr/bin/python3
"""Solve the stirred tank's linear systems again with each solver and judge every answer by the
true residual recomputed here from the returned x (not the solver's own report).

usage: tank_compare_solvers.py SYSTEMS_DIR [--pamg-solve PATH] [--precond pa-amg,boomeramg,none]
                               [--threads 1] [--tol 1e-8] [--max-iter 5000] [--csv OUT.csv]
                               [--repeat K] [--steps 36,72]

SYSTEMS_DIR holds step_N_<system>.mtx and step_N_<system>_rhs.mtx written by
`pamg-mps tank --dump-systems N ...` (system: viscous_x, viscous_y, viscous_z, pressure). Every
system is solved by `pamg-solve --solver bicgstab --precond P` from x0 = 0 (the run itself starts
from the last step's values), x is read back and ||b - A x|| / ||b|| recomputed with scipy.
Prints a Markdown table: iterations, true residual, and setup / solve seconds as ratios to
PA-AMG's on the same system in the same run (wall-clock times are noisy on a shared machine).
"""
import argparse
import csv
import glob
import json
import os
import re
import subprocess
import tempfile

import numpy as np
import scipy.io


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("systems")
    ap.add_argument("--pamg-solve", default="build/amg/tools/pamg-solve")
    ap.add_argument("--precond", default="pa-amg,boomeramg,none")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--max-iter", type=int, default=5000)
    ap.add_argument("--csv", default=None)
    ap.add_argument("--steps", default=None, help="only these steps (comma-separated)")
    ap.add_argument("--repeat", type=int, default=1,
                    help="solve each system this many times and keep the fastest setup and solve (a loaded machine)")
    a = ap.parse_args()
    names = sorted(glob.glob(os.path.join(a.systems, "step_*.mtx")))
    names = [n for n in names if not n.endswith("_rhs.mtx")]
    if a.steps:
        keep = {int(k) for k in a.steps.split(",")}
        names = [n for n in names if int(re.match(r"step_(\d+)_", os.path.basename(n)).group(1)) in keep]
    if not names:
        raise SystemExit(f"{a.systems}: no step_*.mtx files (run pamg-mps tank --dump-systems N)")
    rows = []
    for m in names:
        key = re.match(r"step_(\d+)_(.+)\.mtx", os.path.basename(m))
        step, system = int(key.group(1)), key.group(2)
        rhs = m[:-4] + "_rhs.mtx"
        A = scipy.io.mmread(m).tocsr()
        b = np.asarray(scipy.io.mmread(rhs)).ravel()
        for p in a.precond.split(","):
            best = None
            for _ in range(max(1, a.repeat)):
                with tempfile.TemporaryDirectory() as tmp:
                    xpath = os.path.join(tmp, "x.mtx")
                    cmd = [a.pamg_solve, m, "--rhs", rhs, "--solver", "bicgstab", "--precond", p,
                           "--tol", str(a.tol), "--max-iter", str(a.max_iter), "--threads", str(a.threads),
                           "--json", "-o", xpath]
                    r = subprocess.run(cmd, capture_output=True, text=True)
                    if r.returncode not in (0, 1) or not r.stdout.strip():
                        raise SystemExit(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
                    j = json.loads(r.stdout.strip().splitlines()[-1])
                    x = np.asarray(scipy.io.mmread(xpath)).ravel()
                if best is not None:  # the same solver on the same system: keep the fastest times
                    j["setup_seconds"] = min(j["setup_seconds"], best["setup_seconds"])
                    j["solve_seconds"] = min(j["solve_seconds"], best["solve_seconds"])
                best = j
            j = best
            true = float(np.linalg.norm(b - A @ x) / np.linalg.norm(b))
            rows.append({"step": step, "system": system, "rows": A.shape[0], "nnz": A.nnz, "precond": p,
                         "iterations": j["iterations"], "converged": j["converged"],
                         "reported_residual": j["relative_residual"], "true_residual": true,
                         "setup_seconds": j["setup_seconds"], "solve_seconds": j["solve_seconds"],
                         "threads": j["threads"]})
            print(f"step {step} {system:10s} {p:10s} its {j['iterations']:5d} true residual {true:.2e} "
                  f"setup {j['setup_seconds']:.3f} s solve {j['solve_seconds']:.3f} s", flush=True)
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    base = {(r["step"], r["system"]): r for r in rows if r["precond"] == "pa-amg"}
    print("\n| step | system | rows | solver | iterations | true residual | setup / PA-AMG's | solve / PA-AMG's | (setup+solve) / PA-AMG's |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ref = base.get((r["step"], r["system"]))
        ratio = lambda k: (r[k] / ref[k]) if ref and ref[k] > 0 else float("nan")
        tot = ((r["setup_seconds"] + r["solve_seconds"]) / (ref["setup_seconds"] + ref["solve_seconds"])
               if ref else float("nan"))
        conv = "" if r["converged"] else " (not converged)"
        print(f"| {r['step']} | {r['system']} | {r['rows']} | {r['precond']} | {r['iterations']}{conv} | "
              f"{r['true_residual']:.1e} | {ratio('setup_seconds'):.2f} | {ratio('solve_seconds'):.2f} | {tot:.2f} |")


if __name__ == "__main__":
    main()
