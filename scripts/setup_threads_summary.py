#!/usr/bin/python3
"""Summary of scripts/setup_threads_ab.sh's CSVs: per solver, the setup wall time at 1 and 2
threads of base and branch (each process's fastest round, median and range over the processes),
the 2-thread/1-thread speed-up per round (same round, so the same load), and the aggregation and
Galerkin per level (0, 1, 2+) at the median.

    /usr/bin/python3 scripts/setup_threads_summary.py DIR > DIR/summary.txt
"""
import collections
import csv
import glob
import os
import re
import statistics
import sys


def best_round(path):
    rows = [r for r in csv.DictReader(l for l in open(path) if not l.startswith("#"))]
    setup = {r["round"]: float(r["setup_s"]) for r in rows}
    if not setup:
        return None  # a process still running (or killed): no rows yet
    best = min(setup, key=setup.get)
    phases = collections.defaultdict(float)
    for r in rows:
        if r["round"] != best:
            continue
        level = int(r["level"])
        key = (r["phase"], "all" if level < 0 else str(level) if level < 2 else "2+")
        phases[key] += float(r["seconds"])
        phases[("cpu",) + key] += float(r["cpu_s"])
    load = float(rows[0]["load1"]) if rows and "load1" in rows[0] else float("nan")
    return setup[best], phases, load


def main(d):
    runs = collections.defaultdict(dict)  # (solver, side, t) -> round -> (setup, phases, load)
    for path in glob.glob(os.path.join(d, "*_t[12]_r*.csv")):
        m = re.match(r"(base|branch)_(\w+)_t(\d)_r(\d+)\.csv", os.path.basename(path))
        if not m:
            continue
        side, solver, t, r = m.group(1), m.group(2), int(m.group(3)), int(m.group(4))
        got = best_round(path)
        if got is not None:
            runs[(solver, side, t)][r] = got
    loads = [v[2] for rr in runs.values() for v in rr.values()]
    print(f"# {len(loads)} processes, load1 at their start {min(loads):.1f}-{max(loads):.1f}")
    for solver in sorted({k[0] for k in runs}):
        print(f"\n## --solver {solver}: setup wall s, fastest round of each process")
        print("side    threads  median   min      max      processes")
        for side in ("base", "branch"):
            for t in (1, 2):
                v = [x[0] for x in runs[(solver, side, t)].values()]
                if v:
                    print(f"{side:7} {t:7}  {statistics.median(v):.4f}   {min(v):.4f}   {max(v):.4f}   {len(v)}")
        for side in ("base", "branch"):
            r1, r2 = runs[(solver, side, 1)], runs[(solver, side, 2)]
            sp = [r1[r][0] / r2[r][0] for r in sorted(r1) if r in r2]
            if sp:
                print(f"{side}: 1-thread/2-thread per round " + " ".join(f"{x:.2f}" for x in sp)
                      + f"; median {statistics.median(sp):.2f}")
        print("setup process CPU s (fastest round by wall), median: " + ", ".join(
            f"{side} t{t} {statistics.median([x[1][('cpu', 'setup', 'all')] for x in runs[(solver, side, t)].values()]):.4f}"
            for side in ("base", "branch") for t in (1, 2) if runs[(solver, side, t)]))
        b1, n1 = runs[(solver, "base", 1)], runs[(solver, "branch", 1)]
        ch = [n1[r][0] / b1[r][0] for r in sorted(b1) if r in n1]
        if ch:
            print("branch/base at 1 thread per round " + " ".join(f"{x:.3f}" for x in ch)
                  + f"; median {statistics.median(ch):.3f}")
        print("phase        level  base t1  base t2  branch t1 branch t2   (medians, s)")
        keys = sorted({k for rr in runs.values() for v in rr.values() for k in v[1]
                       if k[0] in ("aggregation", "galerkin")})
        for k in keys:
            cells = []
            for side in ("base", "branch"):
                for t in (1, 2):
                    v = [x[1].get(k, 0.0) for x in runs[(solver, side, t)].values()]
                    cells.append(statistics.median(v) if v else float("nan"))
            print(f"{k[0]:12} {k[1]:5}  " + "  ".join(f"{c:.4f}" for c in cells))


if __name__ == "__main__":
    main(sys.argv[1])
