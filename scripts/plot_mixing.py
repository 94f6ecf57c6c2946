#!/usr/bin/python3
"""Charts of the mixing study (pamg-bench mixing-study CSVs):
  docs/mixing_pe.png     mixing index against Pe per method (MC with error bars)
  docs/mixing_cost.png   deviation from MC against CPU seconds at Pe = 1e4 and 1e6
  docs/mixing_fields.png the concentration in the channel per method at the field Pe
Usage: plot_mixing.py OUT_DIR FIELDS_DIR CSV [CSV ...]"""
import csv
import math
import os
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read(paths):
    """The rows of every CSV, each tagged with its file (its run). A case measured in more
    than one run (method, Pe, grid, particles) keeps the row of the last file given."""
    rows, every = {}, []
    for p in paths:
        with open(p) as f:
            lines = [l for l in f if not l.startswith("#")]
        for r in csv.DictReader(lines):
            for k in ("pe", "mixing_index", "mixing_index_error", "seconds"):
                r[k] = float(r[k])
            # Graded hybrid runs (session 7 on) name their finest lanes; CPU seconds where the
            # CSV has them (session 7 on), else the wall seconds of the 1-thread run.
            r["fine"] = r.get("fine_particles_per_width") or ""
            if r["fine"] == "0":
                r["fine"] = ""
            r["clock"] = "cpu" if r.get("cpu_seconds") else "wall"
            r["secs"] = float(r["cpu_seconds"]) if r.get("cpu_seconds") else r["seconds"]
            r["run"] = p
            # The outlet partition (session 13 on: rows on 1600 bins, from scripts/mixing_bins.py);
            # rows on different partitions are separate cases, each against MC on its own.
            r["bins"] = r.get("outlet_bins") or "100"
            rows[(r["method"], r["pe"], r["grid_resolution"], r["particles_per_width"], r["fine"],
                  r["bins"])] = r
            every.append(r)
    return list(rows.values()), every


# The runs of one scene across every Pe (session 10: scenes/hybrid_study_lane_start.toml, the
# lane-keeping start; w/16 at 1e2, 1e3, lanes w/48, w/160, w/768 above) are drawn as one line.
FINAL = "_s10_"
# Session 11 re-ran MC alone with more walkers at some Pe (mixing_study_s11_mc_*.csv, given after
# the s10 CSVs, so their MC rows replace s10's as the reference); drawn on the s10 MC line.
MORE_MC = "_s11_mc_"
# Session 15: MC at Pe 1e6 converged in its time step (Courant 1/16, 800 000 walkers;
# mixing_study_s15_mc_*bins.csv, given last): the reference at 1e6 on 100 and on 1600 bins
# (at Courant 0.25 MC read M 7.8 % too high there; docs/history/mixing-log.md, "Session 15").
FINE_STEP_MC = "_s15_mc_"


def walkers(r):
    n = int(r["particles_or_cells"])
    return f"{n / 1e6:g} M" if n >= 1000000 else f"{n // 1000} 000"


def label(r):
    if r["bins"] != "100":
        return f"{r['method']}, {r['bins']} outlet bins (s13-s15; the others: 100)"
    if r["method"] == "mc" and FINE_STEP_MC in os.path.basename(r["run"]):
        return f"mc, grid {r['grid_resolution']}: 200 000 walkers (s10), more at some Pe (s11), 1e6: s15"
    if r["method"] == "hybrid" and FINAL in os.path.basename(r["run"]):
        return "hybrid, lane start (s10): w/16 at 1e2-1e3, lanes w/48, w/160, w/768 at 1e4-1e6"
    if r["method"] == "mc" and (FINAL in os.path.basename(r["run"]) or MORE_MC in os.path.basename(r["run"])):
        return f"mc, grid {r['grid_resolution']}: 200 000 walkers (s10), more at some Pe (s11), 1e6: s15"
    if r["method"] == "hybrid" and r["fine"]:
        return f"hybrid graded, w/{r['fine']} to w/{r['particles_per_width']} (grid {r['grid_resolution']})"
    if r["method"] == "hybrid":
        return f"hybrid, l0 = w/{r['particles_per_width']} (grid {r['grid_resolution']})"
    if r["method"] == "mc":
        return f"mc, grid {r['grid_resolution']}"
    return f"{r['method']}, grid {r['grid_resolution']}/w"


def short(r):
    """A point's name on the cost chart (the long labels overlap there)."""
    s10 = " s10" if FINAL in os.path.basename(r["run"]) else ""
    if r["bins"] != "100":
        # the session from the file name (s13: every Pe; s14: MC with 1.6 M walkers at 1e4, 1e5)
        tag = re.search(r"_(s\d+)_", os.path.basename(r["run"]))
        s10 = f" {tag.group(1) if tag else 's13'} {r['bins']} bins"
    if r["method"] == "hybrid" and r["fine"]:
        return f"hybrid{s10} w/{r['fine']} lanes"
    if r["method"] == "hybrid":
        return f"hybrid{s10} w/{r['particles_per_width']}"
    if r["method"] == "mc" and FINE_STEP_MC in os.path.basename(r["run"]):
        return f"mc s15 {r['bins']} bins, Courant 1/16, {walkers(r)} walkers"
    if r["method"] == "mc" and r["bins"] != "100":
        return f"mc{s10}, {walkers(r)} walkers"
    if r["method"] == "mc" and MORE_MC in os.path.basename(r["run"]):
        return f"mc s11 grid {r['grid_resolution']}, {walkers(r)} walkers"
    if r["method"] == "mc":
        return f"mc{s10} grid {r['grid_resolution']}"
    return f"{r['method']} grid {r['grid_resolution']}"


# Every method is compared on one flow: the grid of 16 cells per width (MC on the 32-cell
# flow agrees within its error at Pe 1e5 and 1e6, docs/mixing.md).
REF_GRID = 16


def reference(rows):
    """MC on the reference grid per Pe and partition: (M, standard error, grid)."""
    ref = {}
    for r in rows:
        if r["method"] == "mc" and int(r["grid_resolution"]) == REF_GRID:
            ref[(r["pe"], r["bins"])] = (r["mixing_index"], r["mixing_index_error"], REF_GRID)
    return ref


def main():
    out, fields, paths = sys.argv[1], sys.argv[2], sys.argv[3:]
    rows, every = read(paths)
    groups = {}
    for r in rows:
        groups.setdefault(label(r), []).append(r)
    style = {"mc": "k", "hybrid": "tab:red", "fvm": "tab:blue", "fvm2": "tab:green"}

    fig, ax = plt.subplots(figsize=(10.5, 4.8))
    for name, g in sorted(groups.items()):
        g.sort(key=lambda r: r["pe"])
        m = g[0]["method"]
        finest = max(int(x["grid_resolution"]) for x in rows)
        ls = "-" if int(g[0]["grid_resolution"]) == finest else "--"
        final = FINAL in os.path.basename(g[0]["run"])
        if final or (m == "hybrid" and g[0]["fine"]):
            ls = "-"
        elif m == "hybrid":
            ls = {"16": ":", "24": "--", "32": "-.", "48": (0, (5, 1)),
                  "64": (0, (3, 1, 1, 1, 1, 1))}.get(g[0]["particles_per_width"], "-")
        ax.errorbar([r["pe"] for r in g], [r["mixing_index"] for r in g],
                    yerr=[r["mixing_index_error"] for r in g], marker="o", ms=4, capsize=3,
                    color="tab:purple" if final and m == "hybrid" else style.get(m, "gray"),
                    lw=2.5 if final else 1.5, ls=ls, label=name)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Péclet number U w / D")
    ax.set_ylabel("mixing index M at the outlet")
    ax.set_title("Serpentine channel, Re = 1")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "mixing_pe.png"), dpi=130)

    ref = reference(rows)
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, pe in zip(axes, (1e4, 1e6)):
        if (pe, "100") not in ref:
            continue
        mref, eref, _ = ref[(pe, "100")]
        for name, g in sorted(groups.items()):
            for r in g:
                if r["pe"] != pe or (pe, r["bins"]) not in ref:
                    continue
                mr = ref[(pe, r["bins"])][0]
                dev = abs(r["mixing_index"] - mr) / mr
                if r["method"] == "mc" and int(r["grid_resolution"]) == REF_GRID:
                    dev = max(r["mixing_index_error"] / mr, 1e-4)  # the reference: its standard error
                ax.plot(r["secs"], max(dev, 1e-4), "s" if r["fine"] else "o",
                        color=style.get(r["method"], "gray"))
                # s15's MC on both partitions sits at one point: its 100-bin name goes below it
                below = FINE_STEP_MC in os.path.basename(r["run"]) and r["bins"] == "100"
                ax.annotate(short(r) + (" (wall s)" if r["clock"] == "wall" else ""),
                            (r["secs"], max(dev, 1e-4)), fontsize=6,
                            xytext=(0, -8 if below else 0), textcoords="offset points")
        ax.axhline(0.05, color="gray", ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("CPU seconds, 1 thread (s13, s15: 2 threads, both counted; wall before session 7)")
        ax.set_ylabel("|M - M_mc| / M_mc  (mc: its standard error)")
        m16, e16, _ = ref.get((pe, "1600"), (float("nan"), float("nan"), 0))
        ax.set_title(f"Pe = {pe:g}: M_mc = {mref:.4f} ± {eref:.4f} on 100 bins, {m16:.5f} ± {e16:.5f} on 1600\n"
                     "(each row against MC on its own partition" + ("; MC at Courant 1/16, s15)" if pe == 1e6 else ")"),
                     fontsize=9)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "mixing_cost.png"), dpi=130)

    methods = [m for m in ("mc", "hybrid", "fvm", "fvm2")
               if os.path.exists(os.path.join(fields, m, "field.csv"))]
    if methods:
        fig, axes = plt.subplots(len(methods), 1, figsize=(8, 2.4 * len(methods)), squeeze=False)
        for ax, m in zip(axes[:, 0], methods):
            with open(os.path.join(fields, m, "field.csv")) as f:
                data = list(csv.DictReader(f))
            x = [float(d["x"]) for d in data]
            y = [float(d["y"]) for d in data]
            c = [float(d["c"]) for d in data]
            s = 2.0 if m == "hybrid" else 1.5
            ax.scatter(x, y, c=c, s=s, cmap="coolwarm", vmin=0, vmax=1, marker="s", linewidths=0)
            ax.set_aspect("equal")
            ax.set_title(m, fontsize=9)
            ax.set_xticks([])
            ax.set_yticks([])
        fig.tight_layout()
        fig.savefig(os.path.join(out, "mixing_fields.png"), dpi=130)
    # The table of docs/history/mixing-log.md, "Results": every row against MC at the same Pe
    # (finest grid).
    print("| Pe | method | grid cells/w | particles/w | cells, walkers or particles | M | ± | "
          "(M - M_mc)/M_mc | s | clock | s / s_mc |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    # CPU time over MC's of the same run only (seconds of runs at other loads do not compare).
    # (Every run's MC, also where a later run measured the same case again.)
    secs_mc = {(r["run"], r["pe"]): r["secs"] for r in every
               if r["method"] == "mc" and int(r["grid_resolution"]) == REF_GRID and (r["pe"], r["bins"]) in ref}
    order = {"mc": 0, "hybrid": 1, "fvm2": 2, "fvm": 3}
    for r in sorted(rows, key=lambda r: (r["pe"], order.get(r["method"], 9), int(r["grid_resolution"]),
                                         int(r["particles_per_width"] or 0), int(r["fine"] or 0))):
        mref = ref.get((r["pe"], r["bins"]), (float("nan"),))[0]
        dev = (r["mixing_index"] - mref) / mref
        ppw = r['particles_per_width'] or '-'
        if r["fine"]:
            ppw = f"{r['fine']} → {r['particles_per_width']} (graded)"
        print(f"| {r['pe']:g} | {r['method']} | {r['grid_resolution']} | {ppw} | "
              f"{r['particles_or_cells']} | {r['mixing_index']:.4f} | {r['mixing_index_error']:.4f} | "
              f"{100 * dev:+.1f} % | {r['secs']:.2f} | {r['clock']} | "
              + (f"{r['secs'] / secs_mc[(r['run'], r['pe'])]:.3g} |" if (r["run"], r["pe"]) in secs_mc
                 else "- |"))
    print("wrote", os.path.join(out, "mixing_pe.png"), "mixing_cost.png", "mixing_fields.png")


if __name__ == "__main__":
    main()
