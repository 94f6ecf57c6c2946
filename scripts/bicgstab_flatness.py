#!/usr/bin/python3
"""BiCGSTAB iteration counts of PA-AMG configurations on the hard families over 16x in n.

Issue 12 item 2: anisotropic diffusion (eps = 1e-3, 1e-2) and recirculating
convection-diffusion (Pe = 100) should stay within 1.5x in iterations from 2.5e4 to 4e5
rows with BiCGSTAB. Each configuration is a set of pamg-solve flags; the matrices come from
`pamg-gen grid` (the grids of `pamg-bench suite`). One thread, b = 1, tolerance 1e-8 on the
recomputed residual. CPU seconds are the pamg-solve process's (read included), the setup and
solve columns are pamg-solve's wall times: on a loaded machine compare CPU, and only within
one run.

  scripts/bicgstab_flatness.py [--build build] [--csv bench/results/bicgstab_flatness_s10.csv]
      [--sides 158,316,632] [--configs name,...] [--repeats 1]
"""
import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile

FAMILIES = ["aniso-1e-3", "aniso-1e-2", "convdiff-pe100"]

# name -> pamg-solve flags (all with --solver bicgstab unless said)
CONFIGS = {
    "adaptive": ["--aggregation", "pairwise"],
    "fixed": ["--aggregation", "pairwise", "--cycle-coefficients", "fixed"],
    "fixed-coarse-8000": ["--aggregation", "pairwise", "--cycle-coefficients", "fixed",
                          "--coarse-size", "8000", "--coarse-nonzeros", "80000"],
    "fixed-quality-10": ["--aggregation", "quality", "--cycle-coefficients", "fixed"],
    "fixed-exact-10": ["--aggregation", "quality", "--quality-check", "exact",
                       "--cycle-coefficients", "fixed"],
    "fixed-exact-7": ["--aggregation", "quality", "--quality-check", "exact",
                      "--quality-bound", "7", "--cycle-coefficients", "fixed"],
    "fixed-exact-6.5": ["--aggregation", "quality", "--quality-check", "exact",
                        "--quality-bound", "6.5", "--cycle-coefficients", "fixed"],
    "adaptive-exact-6.5": ["--aggregation", "quality", "--quality-check", "exact",
                           "--quality-bound", "6.5"],
    "fcg-exact-6.5": ["--solver", "fcg", "--aggregation", "quality", "--quality-check", "exact",
                      "--quality-bound", "6.5"],
}


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--csv", default="bench/results/bicgstab_flatness_s10.csv")
    ap.add_argument("--sides", default="158,316,632")
    ap.add_argument("--families", default=",".join(FAMILIES))
    ap.add_argument("--configs", default=",".join(CONFIGS))
    ap.add_argument("--repeats", type=int, default=1, help="runs per cell; least CPU kept")
    a = ap.parse_args()
    gen = os.path.join(a.build, "particles/tools/pamg-gen")
    solve = os.path.join(a.build, "amg/tools/pamg-solve")
    configs = a.configs.split(",")
    for c in configs:
        if c not in CONFIGS:
            sys.exit(f"bicgstab_flatness: unknown configuration '{c}' (known: {', '.join(CONFIGS)})")
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    env = dict(os.environ, OMP_NUM_THREADS="1")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for family in a.families.split(","):
            for side in [int(s) for s in a.sides.split(",")]:
                path = os.path.join(tmp, f"{family}_{side}.petsc")
                subprocess.run([gen, "grid", "--family", family, "-m", str(side), "-o", path],
                               check=True, capture_output=True)
                for c in configs:
                    flags = CONFIGS[c]
                    solver = "bicgstab" if "--solver" not in flags else flags[flags.index("--solver") + 1]
                    best = None
                    for _ in range(a.repeats):
                        cpu0 = child_cpu()
                        p = subprocess.run(["nice", solve, path, "--json", "--threads", "1"] +
                                           (["--solver", "bicgstab"] if "--solver" not in flags else []) +
                                           flags, capture_output=True, text=True, env=env)
                        cpu = child_cpu() - cpu0
                        if not p.stdout.strip():
                            sys.exit(f"bicgstab_flatness: pamg-solve failed on {path} {c}: {p.stderr}")
                        j = json.loads(p.stdout)
                        if best is None or cpu < best[0]:
                            best = (cpu, j)
                    cpu, j = best
                    row = {
                        "commit": commit, "family": family, "rows": j["rows"], "config": c,
                        "solver": solver, "flags": " ".join(flags),
                        "iterations": j["iterations"], "converged": int(j["converged"]),
                        "relative_residual": f'{j["relative_residual"]:.3e}',
                        "levels": j["levels"],
                        "operator_complexity": f'{j["operator_complexity"]:.3f}',
                        "setup_s": f'{j["setup_seconds"]:.4f}', "solve_s": f'{j["solve_seconds"]:.4f}',
                        "process_cpu_s": f"{cpu:.3f}", "load": f"{os.getloadavg()[0]:.1f}",
                    }
                    rows.append(row)
                    print(f'{family:15s} {j["rows"]:7d} {c:20s} it {j["iterations"]:4d} '
                          f'cpu {cpu:6.3f} setup {j["setup_seconds"]:.3f} solve {j["solve_seconds"]:.3f}',
                          flush=True)
                os.remove(path)
    with open(a.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    # Growth per family and configuration: last size against first.
    print("\ngrowth (iterations at the largest size / at the smallest):")
    for family in a.families.split(","):
        for c in configs:
            its = [r["iterations"] for r in rows if r["family"] == family and r["config"] == c]
            print(f"  {family:15s} {c:20s} {' -> '.join(map(str, its))}  {its[-1] / its[0]:.2f}x")


if __name__ == "__main__":
    main()
