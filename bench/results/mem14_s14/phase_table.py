#!/usr/bin/python3
# Per setup phase (summed over levels): median page faults and CPU ms over the cold_ab.sh rounds,
# round 0 (the process's first setup) and round 1 (the second, on memory the first freed),
# main ("base") against the branch. Usage: phase_table.py DIR > phase_table.txt
import csv, glob, os, statistics, sys
from collections import defaultdict

d = sys.argv[1]
data = defaultdict(lambda: defaultdict(list))  # (build, round) -> phase -> [(faults, cpu_ms)]
for path in sorted(glob.glob(os.path.join(d, "setup_profile_*_r*.csv"))):
    build = os.path.basename(path).split("_")[2]
    sums = defaultdict(lambda: [0, 0.0])
    rows = csv.DictReader(l for l in open(path) if not l.startswith("#"))
    for r in rows:
        key = (r["round"], r["phase"])
        sums[key][0] += int(r["page_faults"])
        sums[key][1] += 1e3 * float(r["cpu_s"])
    for (rnd, phase), (pf, ms) in sums.items():
        data[(build, rnd)][phase].append((pf, ms))
phases = sorted({p for v in data.values() for p in v},
                key=lambda p: -statistics.median(x[1] for x in data[("base", "0")].get(p, [(0, 0)])))
cols = [(b, r) for r in ("0", "1") for b in ("base", "branch")]
print("phase (all levels)      " + "".join(f"{b + ' r' + r:>22}" for b, r in cols))
print(" " * 24 + "".join(f"{'faults':>10}{'cpu ms':>12}" for _ in cols))
for p in phases:
    line = f"{p:<24}"
    for c in cols:
        v = data[c].get(p)
        if not v:
            line += f"{'':>22}"
            continue
        line += f"{statistics.median(x[0] for x in v):>10.0f}{statistics.median(x[1] for x in v):>12.2f}"
    print(line)
n = {c: len(data[c].get("setup", [])) for c in cols}
print(f"\nmedians over {n} rounds; faults: SetupPhase::page_faults (minor faults, a 2 MB huge page counts one)")
