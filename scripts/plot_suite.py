#!/usr/bin/python3
"""Chart and markdown table of a `pamg-bench suite` CSV.

    /usr/bin/python3 scripts/plot_suite.py bench/results/suite_1e5_t1.csv --out docs/solver-suite

writes <out>_<csv stem>.png (total time per solver per family, log scale) and prints the table of
docs/history/solver-log.md ("The suite against BoomerAMG"; docs/solver.md keeps the latest):
times, iterations and the ratio of the faster BoomerAMG mode (BiCGSTAB or PCG) to PA-AMG, with
their geometric mean. pa-amg-auto rows are `--precond auto --solver auto` with the default
(automatic) aggregation; pa-amg-flex rows the flexible method (FCG for symmetric matrices, GCR
otherwise) with the aggregation of the row.

Times: the process CPU seconds (total_cpu_s) when the CSV has them (suites from 2cd49c7 on: the
time a solver ran, which a loaded machine does not inflate at 1 thread), else wall seconds
(total_s); --time wall forces the wall ones.
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

OTHERS = ["boomeramg", "boomeramg-pcg", "eigen-ilut"]
LABELS = {"pa-amg": "PA-AMG/BiCGSTAB", "pa-amg-flex": "PA-AMG/flexible",
          "pa-amg-auto": "PA-AMG auto", "pa-amg-auto-point": "PA-AMG auto, point GS",
          "pa-amg-fixed": "PA-AMG/BiCGSTAB fixed",
          "boomeramg": "BoomerAMG/BiCGSTAB", "boomeramg-pcg": "BoomerAMG/PCG",
          "eigen-ilut": "Eigen BiCGSTAB+ILUT"}


def key_of(r):
    """PA-AMG rows of a run with several aggregation kinds are told apart by the kind."""
    agg = r.get("aggregation") or ""
    return f"{r['solver']}/{agg}" if agg else r["solver"]


def label(k):
    solver, _, agg = k.partition("/")
    return LABELS.get(solver, solver) + (f" [{agg}]" if agg else "")


def read(path):
    comments, rows = [], []
    with open(path) as f:
        lines = [l for l in f]
    comments = [l[2:].strip() for l in lines if l.startswith("#")]
    reader = csv.DictReader(l for l in lines if not l.startswith("#"))
    rows = list(reader)
    return comments, rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("--out", default="docs/solver-suite")
    ap.add_argument("--time", choices=["cpu", "wall"], default="cpu")
    o = ap.parse_args()
    comments, rows = read(o.csv)
    tk = "total_cpu_s" if o.time == "cpu" and rows and rows[0].get("total_cpu_s") else "total_s"
    table = {}
    order = []
    ours = []
    for r in rows:
        key = (r["family"], int(r["rows"]))
        if key not in table:
            table[key] = {}
            order.append(key)
        k = key_of(r)
        table[key][k] = r
        if k.startswith("pa-amg") and k not in ours:
            ours.append(k)
    solvers = ours + OTHERS
    # Chart: grouped bars, one group per family.
    fig, ax = plt.subplots(figsize=(14, 5))
    width = 0.8 / len(solvers)
    for k, s in enumerate(solvers):
        xs, ys, failed = [], [], []
        for i, key in enumerate(order):
            r = table[key].get(s)
            if r is None:
                continue
            xs.append(i + (k - (len(solvers) - 1) / 2) * width)
            ys.append(float(r[tk]))
            failed.append(r.get("converged", "1") != "1")
        if not xs:
            continue
        # Hatched: that solve did not reach the tolerance on the recomputed residual.
        bars = ax.bar(xs, ys, width, label=label(s), color=f"C{k}")
        for bar, bad in zip(bars, failed):
            if bad:
                bar.set_hatch("//")
    ax.set_xticks(range(len(order)))
    ax.set_xticklabels([f"{f}\n{n}" for f, n in order], rotation=45, ha="right", fontsize=8)
    ax.set_yscale("log")
    ax.set_ylabel(("CPU " if tk == "total_cpu_s" else "") + "setup + solve, s (true residual 1e-8)")
    threads = rows[0]["threads"] if rows else "?"
    ax.set_title(f"pamg-bench suite, {threads} thread(s): {os.path.basename(o.csv)}")
    ax.legend(fontsize=7)
    fig.tight_layout()
    stem = os.path.splitext(os.path.basename(o.csv))[0]
    png = f"{o.out}_{stem}.png"
    fig.savefig(png, dpi=110)
    print(f"chart: {png}\n")
    for c in comments:
        if c.startswith(("commit", "cpu", "omp_threads", "load_average", "date")):
            print(f"    {c}")
    print()
    cols = [label(s) + " s (it)" for s in solvers] + [f"best BoomerAMG / {label(s)}" for s in ours]
    print("| family | rows | " + " | ".join(cols) + " |")
    print("|---" * (2 + len(cols)) + "|")
    logs = {s: [] for s in ours}
    for key in order:
        t = table[key]

        def cell(s):
            r = t.get(s)
            if r is None:
                return "–"
            mark = "" if r["converged"] == "1" else f" **{r['reason']}**"
            return f"{float(r[tk]):.3g} ({r['iterations']}){mark}"

        boomer = [float(t[s][tk]) for s in ("boomeramg", "boomeramg-pcg")
                  if s in t and t[s]["converged"] == "1"]
        ratios = []
        for s in ours:
            ratio = float("nan")
            if boomer and s in t and t[s]["converged"] == "1":
                ratio = min(boomer) / float(t[s][tk])
                logs[s].append(math.log(ratio))
            ratios.append(f"{ratio:.2f}")
        print(f"| {key[0]} | {key[1]} | " + " | ".join(cell(s) for s in solvers) + " | " +
              " | ".join(ratios) + " |")
    means = []
    for s in ours:
        v = logs[s]
        means.append(f"**{math.exp(sum(v) / len(v)):.2f}** (min {math.exp(min(v)):.2f})" if v else "–")
    print("| **geometric mean** | | " + " | ".join("" for _ in solvers) + " | " + " | ".join(means) + " |")
    print(f"\nRatios above 1: PA-AMG faster than the faster BoomerAMG mode ({tk}).")


if __name__ == "__main__":
    main()
