#!/usr/bin/python3
"""The outlet measure against the partition (docs/mixing.md, "Latest results";
docs/history/mixing-log.md, "The measure: the bin count").

Reads `pamg-mps hybrid` output directories (summary.json with the bin sweep
mixing_index_bins_N, and for the hybrid mixing_index_points; outlet_samples.bin when written
with --samples) and writes
  CSV_OUT            one row per run and partition (bins = N, or "points" for the unbinned
                     hybrid measure): M, its standard error, the noise floor, the outlet mean
  PNG_OUT            M over its 6400-bin value against the bin count per run (star: unbinned)
and prints, from the raw samples, where the layer sits (c = 1/2 on 6400 bins).
A run given as LABEL=DIR:first=N is re-measured here from the first N raw samples (MC: the
first N walkers, since walker k draws stream k; mixing.cpp's estimator re-implemented, checked
against the full run's sweep).
With STUDY_BINS and STUDY_CSV set in the environment, also writes STUDY_CSV: one row per run
in the columns of `pamg-bench mixing-study` that scripts/plot_mixing.py reads, with M on
STUDY_BINS bins (the charts of the converged partition).
Usage: mixing_bins.py CSV_OUT PNG_OUT LABEL=DIR[:first=N] [LABEL=DIR[:first=N] ...]"""
import csv
import json
import math
import os
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_samples(path, with_batch=False):
    """outlet_samples.bin: n (int64), y, c, w (n doubles each), batch (n int32)."""
    with open(path, "rb") as f:
        n = int(np.fromfile(f, dtype=np.int64, count=1)[0])
        y = np.fromfile(f, dtype=np.float64, count=n)
        c = np.fromfile(f, dtype=np.float64, count=n)
        w = np.fromfile(f, dtype=np.float64, count=n)
        b = np.fromfile(f, dtype=np.int32, count=n)
    return (y, c, w, b) if with_batch else (y, c, w)


def binned(y, c, w, bins):
    """mixing.cpp's bin_samples + measure_profile: M with the noise floor subtracted, and the floor."""
    k = np.clip((y * bins).astype(int), 0, bins - 1)
    sw, sw2 = np.bincount(k, w, bins), np.bincount(k, w * w, bins)
    s1, s2 = np.bincount(k, w * c, bins), np.bincount(k, w * c * c, bins)
    ok = sw > 0
    sw, sw2, s1, s2 = sw[ok], sw2[ok], s1[ok], s2[ok]
    mean = s1 / sw
    neff = sw * sw / sw2
    big = neff > 1
    var_in = np.where(big, np.maximum(s2 / sw - mean ** 2, 0) * neff / np.where(big, neff - 1, 1), 0)
    err2 = np.where(big, var_in / neff, 0)
    cbar = (sw * mean).sum() / sw.sum()
    var = (sw * (mean - cbar) ** 2).sum() / sw.sum()
    floor2 = (sw * err2).sum() / sw.sum()
    seg = max(var - floor2, 0) / (cbar * (1 - cbar))
    return 1 - math.sqrt(seg), math.sqrt(floor2), cbar


def remeasure(path, first, sweep, batches=10):
    """The sweep of the first `first` samples: M, its batch standard error, the floor, the mean."""
    y, c, w, b = (a[:first] for a in read_samples(path, True))
    out = {}
    for n in sweep:
        m, floor, cbar = binned(y, c, w, n)
        mb = [binned(y[b == j], c[b == j], w[b == j], n)[0] for j in range(batches)]
        out[n] = (m, float(np.std(mb, ddof=1) / math.sqrt(batches)), floor, cbar)
    return out


def layer_position(y, c, w, bins=6400):
    """Where the flow-weighted profile on `bins` bins crosses c = 1/2 (linear between the filled
    bins; the hybrid's graded lanes leave most of 6400 bins empty, so no width is fitted here)."""
    k = np.clip((y * bins).astype(int), 0, bins - 1)
    ws = np.bincount(k, w, bins)
    cs = np.bincount(k, w * c, bins)
    yc = (np.arange(bins) + 0.5) / bins
    mid = (yc > 0.3) & (yc < 0.7) & (ws > 0)
    yy, pp = yc[mid], cs[mid] / ws[mid]
    i = np.argmax(pp >= 0.5)
    return yy[i - 1] + (0.5 - pp[i - 1]) * (yy[i] - yy[i - 1]) / (pp[i] - pp[i - 1])


def main():
    csv_out, png_out, runs = sys.argv[1], sys.argv[2], sys.argv[3:]
    rows, study = [], []
    study_bins = int(os.environ.get("STUDY_BINS", "0"))
    fig, ax = plt.subplots(figsize=(8, 4.8))
    for spec in runs:
        label, d = spec.split("=", 1)
        first = None
        if ":first=" in d:
            d, first = d.split(":first=")
            first = int(first)
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        det = dict(s["details"])
        sweep = sorted(int(k.rsplit("_", 1)[1]) for k in det
                       if k.startswith("mixing_index_bins_") and not k.endswith("_error"))
        if first is not None:  # re-measured from the raw samples (the C++ sweep checked first)
            path = os.path.join(d, "outlet_samples.bin")
            full = remeasure(path, None, sweep[:2])
            for n in sweep[:2]:
                assert abs(full[n][0] - det[f"mixing_index_bins_{n}"]) < 1e-9 * max(1, abs(full[n][0])) + 1e-12, \
                    (n, full[n][0], det[f"mixing_index_bins_{n}"])
            sub = remeasure(path, first, sweep)
            for n in sweep:
                det[f"mixing_index_bins_{n}"], det[f"mixing_index_bins_{n}_error"], \
                    det[f"noise_floor_bins_{n}"], mean_sub = sub[n]
            det.pop("mixing_index_points", None)
            s = dict(s, mean=mean_sub, samples=first, cpu_seconds=float("nan"))
        for n in sweep:
            rows.append({"run": label, "method": s["method"], "pe": s["pe"], "bins": n,
                         "mixing_index": det[f"mixing_index_bins_{n}"],
                         "mixing_index_error": det[f"mixing_index_bins_{n}_error"],
                         "noise_floor": det[f"noise_floor_bins_{n}"], "mean": s["mean"],
                         "samples": s["samples"], "cpu_seconds": s["cpu_seconds"]})
        if study_bins and first is None:
            # The finest lanes, w / l_min (w = 1 in the study scene); none when uniform.
            lmin, l0 = det.get("l_min", 0.0), det.get("l0", 0.0)
            fine = str(round(1.0 / lmin)) if s["method"] == "hybrid" and lmin < 0.999 * l0 else ""
            study.append({"method": s["method"], "pe": f"{s['pe']:g}",
                          "grid_resolution": s["grid_resolution"],
                          "particles_per_width": s["particles_per_width"] if s["method"] == "hybrid" else "",
                          "particles_or_cells": s["particles_or_cells"],
                          "mixing_index": f"{det[f'mixing_index_bins_{study_bins}']:.6g}",
                          "mixing_index_error": f"{det[f'mixing_index_bins_{study_bins}_error']:.3g}",
                          "noise_floor": f"{det[f'noise_floor_bins_{study_bins}']:.3g}",
                          "mean": f"{s['mean']:.6g}", "seconds": f"{s['seconds']:.3f}",
                          "outlet_bins": study_bins,
                          "fine_particles_per_width": fine,
                          "cpu_seconds": f"{s['cpu_seconds']:.3f}"})
        m = [det[f"mixing_index_bins_{n}"] for n in sweep]
        e = [det[f"mixing_index_bins_{n}_error"] for n in sweep]
        ref = m[-1]  # the finest partition: the curves are M over it (1 = converged)
        line = ax.errorbar(sweep, [v / ref for v in m], yerr=[v / ref for v in e], marker="o", ms=4,
                           capsize=3, label=label)
        if "mixing_index_points" in det:
            rows.append({"run": label, "method": s["method"], "pe": s["pe"], "bins": "points",
                         "mixing_index": det["mixing_index_points"],
                         "mixing_index_error": det["mixing_index_points_error"],
                         "noise_floor": 0.0, "mean": s["mean"], "samples": s["samples"],
                         "cpu_seconds": s["cpu_seconds"]})
            ax.plot(sweep[-1] * 1.3, det["mixing_index_points"] / ref, "*", ms=9,
                    color=line[0].get_color())
        bin_path = os.path.join(d, "outlet_samples.bin")
        if os.path.exists(bin_path):
            yi = layer_position(*read_samples(bin_path))
            print(f"{label}: c = 1/2 at y = {yi:.5f} w ({100 * yi % 1:.2f} of a bin of 100 past its edge)")
    with open(csv_out, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        wr.writeheader()
        for r in rows:
            wr.writerow({k: (f"{v:.7g}" if isinstance(v, float) else v) for k, v in r.items()})
    if study:
        with open(os.environ["STUDY_CSV"], "w", newline="") as f:
            f.write(f"# scripts/mixing_bins.py from pamg-mps hybrid runs: M on {study_bins} outlet bins\n")
            wr = csv.DictWriter(f, fieldnames=list(study[0].keys()))
            wr.writeheader()
            wr.writerows(study)
    ax.set_xscale("log", base=2)
    ax.set_xlabel("equal bins across the outlet")
    ax.set_ylabel("M / M on 6400 bins (MC: noise floor subtracted)")
    ax.set_title("The binned outlet measure against the partition (star: hybrid unbinned)")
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
