#!/usr/bin/env python3
"""The adaptive against the fixed-coefficient K-cycle in the moving tank run
(docs/history/tank-log.md, "The fixed-coefficient cycle in the run"): one row per run directory
pN_<cycle> under RUNS (summary.json, time.txt of /usr/bin/time -v), a CSV and a markdown table on
stdout. A run that stopped has no summary.json: its row says so, with the CPU time it used."""
import argparse
import csv
import json
import os
import re


def cpu_seconds(path):
    try:
        text = open(path).read()
    except OSError:
        return None
    user = re.search(r"User time \(seconds\): ([\d.]+)", text)
    sys_ = re.search(r"System time \(seconds\): ([\d.]+)", text)
    peak = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
    return (float(user.group(1)) + float(sys_.group(1)) if user and sys_ else None,
            int(peak.group(1)) / 1024 if peak else None)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs")
    ap.add_argument("--csv", required=True)
    a = ap.parse_args()
    rows = []
    for d in sorted(os.listdir(a.runs)):
        m = re.fullmatch(r"p(\d+)_(adaptive|fixed)", d)
        if not m:
            continue
        path = os.path.join(a.runs, d)
        cpu, peak = cpu_seconds(os.path.join(path, "time.txt")) or (None, None)
        row = {"requested": int(m.group(1)), "cycle": m.group(2), "cpu_s": cpu, "peak_mib": peak}
        try:
            j = json.load(open(os.path.join(path, "summary.json")))
            row.update(particles=j["particles"], steps=j["steps"], ppe_iterations=j["pressure_iterations"],
                       viscous_iterations=j["viscous_iterations"], torque=j["torque"], np_re=j["np_re"])
        except OSError:
            row.update(particles="", steps="stopped", ppe_iterations="", viscous_iterations="", torque="", np_re="")
        rows.append(row)
    rows.sort(key=lambda r: (r["requested"], r["cycle"]))
    keys = ["requested", "particles", "cycle", "steps", "ppe_iterations", "viscous_iterations", "cpu_s", "peak_mib",
            "torque", "np_re"]
    with open(a.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    print("| " + " | ".join(keys) + " |")
    print("|" + "---|" * len(keys))
    for r in rows:
        print("| " + " | ".join(f"{r[k]:.4g}" if isinstance(r[k], float) else str(r[k]) for k in keys) + " |")


if __name__ == "__main__":
    main()
