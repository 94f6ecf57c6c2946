#!/usr/bin/env python3
"""The K-cycle construction's phases from pamg-bench setup-profile CSVs, base against branch.

Each CSV is one process (files named ..._base_... or ..._branch_...); its round 0 is the cold
first setup (fresh pages: what pamg-solve pays), its later rounds reuse freed memory ("warm":
the later round of least setup CPU). Prints, per side, the median over processes of each phase
summed over levels, in fine-level SpMV-equivalents of CPU time (cpu_spmv_equivalents), with the
page faults, and level 0 alone.

  /usr/bin/python3 scripts/cycle_phase_ab.py bench/results/cyc13_s13/setup_t1_*.csv
"""
import csv
import statistics
import sys
from collections import defaultdict

PHASES = ["cycle_colour", "cycle_lines", "cycle_upper", "cycle_ranges", "cycle_kernel"]


def read(path):
    rows = [r for r in csv.DictReader(line for line in open(path) if not line.startswith("#"))]
    per_round = defaultdict(lambda: defaultdict(float))
    for r in rows:
        rd, ph, lvl = int(r["round"]), r["phase"], r["level"]
        eq, faults = float(r["cpu_spmv_equivalents"]), int(r["page_faults"])
        if ph in PHASES:
            per_round[rd][ph] += eq
            per_round[rd][ph + ":faults"] += faults
            per_round[rd]["cycle"] += eq
            per_round[rd]["cycle:faults"] += faults
            if lvl == "0":
                per_round[rd][ph + ":L0"] += eq
        elif ph == "setup":
            per_round[rd]["setup"] = eq
            per_round[rd]["load1"] = float(r["load1"])
    return per_round


def main(paths):
    sides = defaultdict(list)
    for p in paths:
        sides["branch" if "_branch_" in p else "base"].append(read(p))
    keys = ([ph for ph in PHASES] + ["cycle", "setup"] + [ph + ":L0" for ph in PHASES[:3]] +
            ["cycle:faults"])
    print("side,rounds,processes," + ",".join(keys) + ",load1")
    for side in ("base", "branch"):
        for label in ("cold", "warm"):
            # cold: round 0; warm: the process's later round of least setup CPU
            runs = []
            for run in sides[side]:
                later = [run[rd] for rd in run if rd > 0]
                if label == "cold" and 0 in run:
                    runs.append(run[0])
                elif label == "warm" and later:
                    runs.append(min(later, key=lambda r: r["setup"]))
            if not runs:
                continue
            med = [statistics.median(r[k] for r in runs) for k in keys]
            load = statistics.median(r["load1"] for r in runs)
            print(f"{side},{label},{len(runs)}," + ",".join(f"{v:.3f}" for v in med) +
                  f",{load:.1f}")


if __name__ == "__main__":
    main(sys.argv[1:])
