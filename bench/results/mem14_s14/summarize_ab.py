#!/usr/bin/python3
# Medians (and ranges) of cold_ab.sh's two CSVs, base (main) against branch.
#   summarize_ab.py DIR
import csv, os, statistics, sys
d = sys.argv[1]
def rows(name):
    return list(csv.DictReader(open(os.path.join(d, name))))
def stat(v):
    return f"median {statistics.median(v):.3f} (range {min(v):.3f}-{max(v):.3f}, n={len(v)})"
s = rows("cold_solve_ab.csv")
print("cold pamg-solve --precond auto --solver auto, seed, 1 thread")
for b in ("base", "branch"):
    r = [x for x in s if x["build"] == b]
    print(f"  {b:6} setup_cpu_s {stat([float(x['setup_cpu_s']) for x in r])}")
    print(f"  {b:6} setup_s     {stat([float(x['setup_s']) for x in r])}")
    print(f"  {b:6} user+sys s  {stat([float(x['user_s']) + float(x['sys_s']) for x in r])}")
    print(f"  {b:6} sys s       {stat([float(x['sys_s']) for x in r])}")
    print(f"  {b:6} wall s      {stat([float(x['wall_s']) for x in r])}")
    print(f"  {b:6} peak RSS MB {stat([float(x['peak_rss_mb']) for x in r])}")
    print(f"  {b:6} iterations {sorted({x['iterations'] for x in r})}, residual {sorted({x['relative_residual'] for x in r})}, x md5 {sorted({x['x_md5'] for x in r})}")
pairs = {}
for x in s: pairs.setdefault(x["round"], {})[x["build"]] = float(x["setup_cpu_s"])
diff = [p["branch"] - p["base"] for p in pairs.values() if len(p) == 2]
print(f"  paired setup_cpu_s branch - base: {stat(diff)}; branch lower in {sum(v < 0 for v in diff)} of {len(diff)}")
print(f"  load1 {min(float(x['load1']) for x in s)}-{max(float(x['load1']) for x in s)}")
p = rows("cold_setup_profile_ab.csv")
print("setup-profile --solver auto --hand-over, 2 rounds per process, CPU SpMV-equivalents")
for rnd in ("0", "1"):
    for b in ("base", "branch"):
        r = [x for x in p if x["build"] == b and x["setup_round"] == rnd]
        print(f"  round {rnd} {b:6} cpu_spmv_eq {stat([float(x['cpu_spmv_eq']) for x in r])}; setup_cpu_s {stat([float(x['setup_cpu_s']) for x in r])}")
for b in ("base", "branch"):
    best = [min(float(x["cpu_spmv_eq"]) for x in p if x["build"] == b and x["round"] == k)
            for k in sorted({x["round"] for x in p})]
    print(f"  best of the process's rounds (the goal row's rule) {b:6}: {stat(best)}")
