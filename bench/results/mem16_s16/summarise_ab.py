# Medians (and ranges) per binary of a bench/seed_cold_ab.sh CSV, and the paired differences.
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
cols = ["setup_s", "setup_cpu_s", "solve_s", "solve_cpu_s", "setup_plus_solve_s", "cpu_user_s",
        "cpu_sys_s", "peak_rss_mb", "memory_mb"]
by = {}
for r in rows:
    r["cpu_total_s"] = str(float(r["cpu_user_s"]) + float(r["cpu_sys_s"]))
    by.setdefault(r["binary"], []).append(r)
cols.append("cpu_total_s")
print("rounds %d, load %s-%s, md5 %s, iterations %s" % (
    len(by["base"]), min(r["load1"] for r in rows), max(r["load1"] for r in rows),
    sorted({r["x_md5"] for r in rows}), sorted({r["iterations"] for r in rows})))
print("%-20s %22s %22s %9s" % ("column", "base median [min-max]", "branch median [min-max]", "paired"))
for c in cols:
    b = [float(r[c]) for r in by["base"]]; x = [float(r[c]) for r in by["branch"]]
    rounds = {r["round"]: float(r[c]) for r in by["base"]}
    diffs = [float(r[c]) - rounds[r["round"]] for r in by["branch"] if r["round"] in rounds]
    print("%-20s %8.3f [%.3f-%.3f] %8.3f [%.3f-%.3f] %+9.3f" % (
        c, statistics.median(b), min(b), max(b), statistics.median(x), min(x), max(x),
        statistics.median(diffs)))
lower = sum(1 for r in by["branch"] for q in by["base"]
            if q["round"] == r["round"] and float(r["setup_plus_solve_s"]) < float(q["setup_plus_solve_s"]))
print("branch lower setup+solve wall in %d of %d rounds" % (lower, len(by["branch"])))
