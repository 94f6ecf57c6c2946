#!/usr/bin/python3
"""One run's M on another partition as a mixing-study CSV row, for scripts/plot_mixing.py.

scripts/mixing_bins.py writes a run's M on every bin count (BINS_CSV) but its STUDY_CSV on one
count only; when the run directory is gone, this takes the row of BINS bins from BINS_CSV and
the rest (walkers, seconds, cpu_seconds) from STUDY_CSV, the same run's mixing-study row.
(Session 15's MC at Courant 1/16 on 100 bins, the charts' 100-bin reference at Pe 1e6.)
Usage: mixing_study_row.py BINS_CSV RUN_LABEL BINS STUDY_CSV OUT_CSV"""
import csv
import sys


def main():
    bins_csv, run, bins, study_csv, out = sys.argv[1:6]
    b = [r for r in csv.DictReader(open(bins_csv)) if r["run"] == run and r["bins"] == bins]
    if len(b) != 1:
        sys.exit(f"mixing_study_row.py: {len(b)} rows of run '{run}' on {bins} bins in {bins_csv}")
    with open(study_csv) as f:
        s = list(csv.DictReader(l for l in f if not l.startswith("#")))
    if len(s) != 1:
        sys.exit(f"mixing_study_row.py: {study_csv} has {len(s)} rows, one expected")
    row = s[0]
    for k in ("mixing_index", "mixing_index_error", "noise_floor"):
        row[k] = b[0][k]
    row["outlet_bins"] = bins
    with open(out, "w", newline="") as f:
        f.write(f"# scripts/mixing_study_row.py: run '{run}' on {bins} bins from {bins_csv}; "
                f"walkers and seconds from {study_csv} (the same run)\n")
        w = csv.DictWriter(f, fieldnames=list(row.keys()))
        w.writeheader()
        w.writerow(row)
    print("wrote", out)


if __name__ == "__main__":
    main()
