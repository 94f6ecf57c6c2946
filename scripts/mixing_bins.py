#!/usr/bin/python3
"""The outlet measure against the partition (docs/mixing.md, "The measure: the bin count").

Reads `pamg-mps hybrid` output directories (summary.json with the bin sweep
mixing_index_bins_N, and for the hybrid mixing_index_points; outlet_samples.bin when written
with --samples) and writes
  CSV_OUT            one row per run and partition (bins = N, or "points" for the unbinned
                     hybrid measure): M, its standard error, the noise floor, the outlet mean
  PNG_OUT            M against the bin count per run (points as a dashed line)
and prints, from the raw samples, the layer's position and width: an erf fitted to the
flow-weighted profile on 6400 bins, c = (1 + erf((y - y_i) / delta)) / 2.
Usage: mixing_bins.py CSV_OUT PNG_OUT LABEL=DIR [LABEL=DIR ...]"""
import csv
import json
import math
import os
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_samples(path):
    """outlet_samples.bin: n (int64), y, c, w (n doubles each), batch (n int32)."""
    with open(path, "rb") as f:
        n = int(np.fromfile(f, dtype=np.int64, count=1)[0])
        y = np.fromfile(f, dtype=np.float64, count=n)
        c = np.fromfile(f, dtype=np.float64, count=n)
        w = np.fromfile(f, dtype=np.float64, count=n)
    return y, c, w


def layer_fit(y, c, w, bins=6400):
    """Position and width of the layer: the flow-weighted profile on `bins` bins, and the erf
    with the same crossing (c = 1/2, linear between bins) and the same integral of c (1 - c)
    over the layer: for c = (1 + erf(s / delta)) / 2, int c (1 - c) dy = delta / sqrt(2 pi)."""
    k = np.clip((y * bins).astype(int), 0, bins - 1)
    ws = np.bincount(k, w, bins)
    cs = np.bincount(k, w * c, bins)
    ok = ws > 0
    yc = (np.arange(bins) + 0.5) / bins
    prof = np.where(ok, cs / np.where(ok, ws, 1), np.nan)
    mid = (yc > 0.3) & (yc < 0.7) & ok
    yy, pp = yc[mid], prof[mid]
    i = np.argmax(pp >= 0.5)
    yi = yy[i - 1] + (0.5 - pp[i - 1]) * (yy[i] - yy[i - 1]) / (pp[i] - pp[i - 1])
    near = np.abs(yy - yi) < 0.05
    # c(1 - c) of the binned profile; for MC the within-bin variance of 0/1 walkers is the same
    # quantity, so the bin means are used (the binning blurs a layer of 0.003 by 1/6400 only).
    mix = np.nansum(pp[near] * (1 - pp[near])) / bins
    return yi, mix * math.sqrt(2 * math.pi)


def main():
    csv_out, png_out, runs = sys.argv[1], sys.argv[2], sys.argv[3:]
    rows = []
    fig, ax = plt.subplots(figsize=(8, 4.8))
    for spec in runs:
        label, d = spec.split("=", 1)
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        det = s["details"]
        sweep = sorted(int(k.rsplit("_", 1)[1]) for k in det
                       if k.startswith("mixing_index_bins_") and not k.endswith("_error"))
        for n in sweep:
            rows.append({"run": label, "method": s["method"], "pe": s["pe"], "bins": n,
                         "mixing_index": det[f"mixing_index_bins_{n}"],
                         "mixing_index_error": det[f"mixing_index_bins_{n}_error"],
                         "noise_floor": det[f"noise_floor_bins_{n}"], "mean": s["mean"],
                         "samples": s["samples"], "cpu_seconds": s["cpu_seconds"]})
        m = [det[f"mixing_index_bins_{n}"] for n in sweep]
        e = [det[f"mixing_index_bins_{n}_error"] for n in sweep]
        line = ax.errorbar(sweep, m, yerr=e, marker="o", ms=4, capsize=3, label=label)
        if "mixing_index_points" in det:
            rows.append({"run": label, "method": s["method"], "pe": s["pe"], "bins": "points",
                         "mixing_index": det["mixing_index_points"],
                         "mixing_index_error": det["mixing_index_points_error"],
                         "noise_floor": 0.0, "mean": s["mean"], "samples": s["samples"],
                         "cpu_seconds": s["cpu_seconds"]})
            ax.axhline(det["mixing_index_points"], color=line[0].get_color(), ls="--", lw=1)
        bin_path = os.path.join(d, "outlet_samples.bin")
        if os.path.exists(bin_path):
            yi, delta = layer_fit(*read_samples(bin_path))
            print(f"{label}: layer at y = {yi:.5f} w (a bin edge of 100 at 0.50; {100 * yi % 1:.2f} "
                  f"of a bin in), erf width delta = {delta:.5f} w")
    with open(csv_out, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        wr.writeheader()
        for r in rows:
            wr.writerow({k: (f"{v:.7g}" if isinstance(v, float) else v) for k, v in r.items()})
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("equal bins across the outlet")
    ax.set_ylabel("mixing index M (MC: noise floor subtracted)")
    ax.set_title("The binned outlet measure against the partition (dashed: hybrid unbinned)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png_out, dpi=130)
    for r in rows:
        print(f"{r['run']:>28} {r['bins']!s:>6}: M = {r['mixing_index']:.6f} ± "
              f"{r['mixing_index_error']:.2g} (floor {r['noise_floor']:.2g})")
    print("wrote", csv_out, png_out)


if __name__ == "__main__":
    main()
