#!/usr/bin/python3
"""MC's time step at Pe 1e6 against the thin-layer model (docs/mixing.md, "Session 15").

Reads the CSVs of `pamg-mps hybrid-thin-layer`: the trace rows (--out: kind, velocity, step,
speed_sq, M_thin_pe_1e+06, ...) and the band rows (--band-out: courant, dt, mixing_index,
mixing_index_error), and mixing_bins_s13.csv for the full runs on 1600 bins (MC 3.2 M walkers,
the hybrid w/768); extra full MC runs as LABEL=DT:M:ERR. Writes PNG_OUT: M against MC's dt.
Usage: plot_thin_layer.py PNG_OUT TRACE_CSV BINS_CSV BAND_CSV [BAND_CSV ...] [LABEL=DT:M:ERR ...]"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    png, trace_csv, bins_csv = sys.argv[1:4]
    band_csvs = [a for a in sys.argv[4:] if "=" not in a]
    extra = [a for a in sys.argv[4:] if "=" in a]
    band = sorted((r for p in band_csvs for r in rows(p)), key=lambda r: float(r["dt"]))
    traces = rows(trace_csv)
    bins = [r for r in rows(bins_csv) if r["bins"] == "1600" and r["pe"] == "1000000"]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    dts = [float(r["dt"]) for r in band]
    ax.errorbar(dts, [float(r["mixing_index"]) for r in band],
                yerr=[2 * float(r["mixing_index_error"]) for r in band], fmt="o-", color="C0",
                capsize=3, label="MC, walkers in a band around the layer (±2 SE)")
    for r in bins:
        if r["method"] == "mc" and "3.2M" in r["run"]:
            ax.errorbar([dts[-1] if not dts else max(dts)], [float(r["mixing_index"])],
                        yerr=[2 * float(r["mixing_index_error"])], fmt="s", color="C3", capsize=3,
                        label="MC, 3.2 M walkers, full run (s13)")
        if r["method"] == "hybrid":
            m, e = float(r["mixing_index"]), float(r["mixing_index_error"])
            ax.axhspan(m - 2 * e, m + 2 * e, color="C2", alpha=0.25)
            ax.axhline(m, color="C2", label="hybrid w/768 lanes (s13, ±2 SE)")
    for e in extra:
        label, v = e.split("=", 1)
        dt, m, err = (float(x) for x in v.split(":"))
        ax.errorbar([dt], [m], yerr=[2 * err], fmt="D", color="C4", capsize=3, label=label)
    for r in traces:
        if r["kind"] == "trace" and r["step"] in ("mc/64", "hybrid/64"):
            ax.axhline(float(r["M_thin_pe_1e+06"]), ls="--", color="k" if r["velocity"] == "pollock" else "C1",
                       label=f"thin-layer model, {r['velocity']} velocity (D = 0 trace)")
    ax.set_xlim(left=0.0)
    ax.set_xlabel("MC time step dt")
    ax.set_ylabel("mixing index M at the outlet (Pe 1e6)")
    ax.set_title("Pe 1e6: MC's time step against the thin-layer model")
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main()
