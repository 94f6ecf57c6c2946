#!/usr/bin/python3
"""Level 0's four setup phases (two aggregation passes, two Galerkin products) from the CSVs of
ab_setup_profile.sh: per process the round with the fastest setup (as setup-profile keeps it),
then the median over the processes of each side, in seconds and fine SpMV-equivalents (each
round's own SpMV). Usage: summarise_ab.py OUT_DIR [THREADS]"""
import csv, glob, statistics, sys

out, threads = sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "1"


def best_round(path):
    rounds = {}
    with open(path) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            if row["threads"] != threads:
                continue
            rounds.setdefault(row["round"], []).append(row)
    best = min(rounds.values(), key=lambda rows: float(rows[0]["setup_s"]))
    spmv = float(best[0]["spmv_s"])
    level0 = [r for r in best if r["level"] == "0" and r["phase"] in ("aggregation", "galerkin")]
    phases = [(r["phase"], float(r["seconds"])) for r in level0]  # in order: agg, gal, agg, gal
    return {"phases": phases, "spmv": spmv, "setup": float(best[0]["setup_s"]),
            "load": best[0]["load1"]}


print("side,processes,aggregation0_s,galerkin0_s,aggregation0b_s,galerkin0b_s,level0_s,"
      "level0_spmv_eq,setup_s,setup_spmv_eq,spmv_s,loads")
for side in ("base", "branch"):
    runs = [best_round(p) for p in sorted(glob.glob(f"{out}/{side}_r*.csv"))]
    med = lambda v: statistics.median(v)
    cols = [med([r["phases"][k][1] for r in runs]) for k in range(4)]
    level0 = med([sum(s for _, s in r["phases"]) for r in runs])
    eq = med([sum(s for _, s in r["phases"]) / r["spmv"] for r in runs])
    setup = med([r["setup"] for r in runs])
    setup_eq = med([r["setup"] / r["spmv"] for r in runs])
    spmv = med([r["spmv"] for r in runs])
    print(f"{side},{len(runs)}," + ",".join(f"{c:.4f}" for c in cols) +
          f",{level0:.4f},{eq:.2f},{setup:.4f},{setup_eq:.2f},{spmv:.5f}," +
          "/".join(r["load"] for r in runs))
