#!/usr/bin/python3
"""The summary of bench/issue12_goals.sh: one row per goal of issue 12's closing note.

    /usr/bin/python3 scripts/issue12_goals.py --dir DIR --csv DIR/issue12_goals.csv [header options]

reads DIR/issue12_seed.csv, issue12_suite_t{1,2}.csv, issue12_setup_t{1,2}.csv and
issue12_dam_break_t{1,2}.csv and writes measurement,threads,size,basis,value,goal,met,detail.
basis says which clock: cpu (process CPU seconds, which a loaded machine does not inflate at one
thread) or wall. At two threads only wall ratios are given for times (CPU seconds add the two
threads up). A solve counts only when its recomputed residual met the tolerance: a failed
PA-AMG solve fails its goal, a failed BoomerAMG solve is no reference.
"""
import argparse
import csv
import math
import os
import sys

THREADS = (1, 2)


def read(path):
    if not os.path.exists(path):
        sys.exit(f"issue12_goals.py: {path} is missing (did bench/issue12_goals.sh finish?)")
    with open(path) as f:
        lines = f.readlines()
    comments = [l[1:].strip() for l in lines if l.startswith("#")]
    return comments, list(csv.DictReader(l for l in lines if not l.startswith("#")))


def judge(value, goal):
    """goal is '>= x', '<= x' or '' (reported, no goal)."""
    if not goal:
        return ""
    if value is None or math.isnan(value):
        return "no"
    op, bound = goal.split()
    return "yes" if (value >= float(bound) if op == ">=" else value <= float(bound)) else "no"


class Summary:
    def __init__(self):
        self.rows = []

    def add(self, measurement, threads, size, basis, value, goal="", detail="", met=None):
        met = judge(value, goal) if met is None else met
        text = "nan" if value is None or math.isnan(value) else f"{value:.4g}"
        self.rows.append([measurement, threads, size, basis, text, goal, met, detail])


def bases(threads):
    return ("cpu", "wall") if threads == 1 else ("wall",)


def seed(s, d, n):
    _, rows = read(os.path.join(d, "issue12_seed.csv"))
    for t in THREADS:
        best = {}
        for r in rows:
            if int(r["threads"]) != t:
                continue
            b = best.setdefault(r["config"], {"cpu": math.inf, "wall": math.inf, "ok": 0, "runs": 0,
                                              "it": r["iterations"], "reasons": set()})
            b["runs"] += 1
            b["reasons"].add(r["reason"])
            if r["ok"] == "1":
                b["ok"] += 1
                b["cpu"] = min(b["cpu"], float(r["cpu_s"]))
                b["wall"] = min(b["wall"], float(r["total_s"]))
        boomer = best.get("boomeramg")
        for config, label in (("pa-amg", "PA-AMG/BiCGSTAB"), ("pa-amg-auto", "PA-AMG auto")):
            pa = best.get(config)
            for basis in bases(t):
                value, failed = math.nan, []
                for name, b in ((config, pa), ("boomeramg", boomer)):
                    if not b or not b["ok"]:
                        why = "/".join(sorted(b["reasons"])) if b else "no run"
                        failed.append(f"{name} not converged ({why})")
                if failed:
                    detail = "; ".join(failed)
                else:
                    value = boomer[basis] / pa[basis]
                    detail = (f"BoomerAMG/BiCGSTAB {boomer[basis]:.3f} s / {label} {pa[basis]:.3f} s, "
                              f"best of {pa['runs']}; iterations {pa['it']} vs {boomer['it']}")
                s.add(f"seed_vs_boomeramg_{config}", t, n, basis, value, ">= 2" if t == 1 else "",
                      detail)


def suite(s, d, n):
    for t in THREADS:
        _, rows = read(os.path.join(d, f"issue12_suite_t{t}.csv"))
        table, order = {}, []
        for r in rows:
            key = r["family"]
            if key not in table:
                table[key] = {}
                order.append(key)
            table[key][r["solver"]] = r
        for basis in bases(t):
            col = "total_cpu_s" if basis == "cpu" else "total_s"
            for solver in ("pa-amg", "pa-amg-auto"):
                ratios, failed, noref = {}, [], []
                for fam in order:
                    row = table[fam]
                    boomer = [float(row[b][col]) for b in ("boomeramg", "boomeramg-pcg")
                              if b in row and row[b]["converged"] == "1"]
                    ours = row.get(solver)
                    if ours is None or ours["converged"] != "1":
                        failed.append(fam)
                    elif not boomer:
                        noref.append(fam)
                    else:
                        ratios[fam] = min(boomer) / float(ours[col])
                notes = []
                if failed:
                    notes.append("PA-AMG not converged: " + " ".join(failed))
                if noref:
                    notes.append("no converged BoomerAMG: " + " ".join(noref))
                mean = math.exp(sum(map(math.log, ratios.values())) / len(ratios)) if ratios else math.nan
                s.add(f"suite_geomean_{solver}", t, n, basis, mean, ">= 1.5",
                      "; ".join([f"{len(ratios)} of {len(order)} families"] + notes))
                worst = min(ratios, key=ratios.get) if ratios else None
                low = sorted(f for f, v in ratios.items() if v < 0.8)
                detail = [f"min {worst}" if worst else "no ratio"]
                if low:
                    detail.append("below 0.8: " + " ".join(low))
                s.add(f"suite_min_{solver}", t, n, basis, ratios[worst] if worst else math.nan, ">= 0.8",
                      "; ".join(detail + notes), met="no" if failed else None)


def setup(s, d, n):
    # Two setups of the seed: BiCGSTAB's (plain pairing, the series measured since session 9,
    # file issue12_setup_t{t}.csv) and the library default's, `auto` with the matrix handed over as
    # pamg-solve does (quality pairing; issue12_setup_auto_t{t}.csv, since session 12). The second
    # is optional so that older result directories still summarise.
    for suffix, tag in (("", ""), ("_auto", "_auto")):
        best = {}
        for t in THREADS:
            path = os.path.join(d, f"issue12_setup{suffix}_t{t}.csv")
            if suffix and not os.path.exists(path):
                break
            _, rows = read(path)
            runs = [r for r in rows if r["phase"] == "setup" and int(r["threads"]) == t]
            if not runs:
                sys.exit(f"issue12_goals.py: {os.path.basename(path)} has no setup row at {t} thread(s)")
            fastest = min(runs, key=lambda r: float(r["seconds"]))
            best[t] = float(fastest["seconds"])
            eq = {"wall": float(fastest["spmv_equivalents"]),
                  "cpu": min(float(r["cpu_spmv_equivalents"]) for r in runs)}
            for basis in ("cpu", "wall"):  # SpMV-equivalents are a ratio of like times: both clocks
                s.add(f"setup_spmv_equivalents{tag}", t, n, basis, eq[basis], "<= 15",
                      f"setup {best[t]:.4f} s wall, best of {len(runs)}; {fastest['iterations']} iterations")
        if len(best) == len(THREADS):
            s.add(f"setup_speedup_2_threads{tag}", 2, n, "wall", best[1] / best[2], ">= 1.6",
                  f"setup {best[1]:.4f} s at 1 thread / {best[2]:.4f} s at 2 (separate processes)")


def dam(s, d, n):
    for t in THREADS:
        _, rows = read(os.path.join(d, f"issue12_dam_break_t{t}.csv"))
        by = {r["reuse"]: r for r in rows if r["solver"] == "pa-amg"}
        if "0" not in by or "1" not in by:
            sys.exit(f"issue12_goals.py: issue12_dam_break_t{t}.csv lacks the reuse off/on rows")
        off, on = by["0"], by["1"]
        bad = int(off["unconverged_steps"]) + int(on["unconverged_steps"])
        failed = "no" if bad else None
        note = f"; {bad} PPE solves not converged" if bad else ""
        for name, r in (("full", off), ("reuse", on)):
            s.add(f"dam_us_per_particle_step_{name}", t, n, "wall", float(r["step_us_per_particle"]), "",
                  f"{r['steps']} steps, {r['iterations']} iterations/step, {r['full_setups']} full setups"
                  + note)
        for basis, col in (("cpu", "setup_share_cpu"), ("wall", "setup_share")):
            a, b = float(off[col]), float(on[col])
            s.add("dam_setup_share_full", t, n, basis, a)
            s.add("dam_setup_share_reuse", t, n, basis, b)
            s.add("dam_setup_share_ratio", t, n, basis, b / a if a > 0 else math.nan, "<= 0.5",
                  f"reuse {b:.3f} / full {a:.3f}" + note, met=failed)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", required=True)
    ap.add_argument("--csv", required=True)
    for opt in ("size", "commit", "load-before", "load-after", "started"):
        ap.add_argument(f"--{opt}", default="")
    ap.add_argument("--seed-rows", default="")
    ap.add_argument("--suite-rows", default="")
    ap.add_argument("--dam-particles", default="")
    o = ap.parse_args()
    s = Summary()
    seed(s, o.dir, o.seed_rows)
    suite(s, o.dir, o.suite_rows)
    setup(s, o.dir, o.seed_rows)
    dam(s, o.dir, o.dam_particles)
    comments, _ = read(os.path.join(o.dir, "issue12_suite_t1.csv"))
    machine = [c for c in comments if c.startswith(("cpu:", "cores:", "hypre:"))]
    with open(o.csv, "w", newline="") as f:
        f.write(f"# issue12_goals: bench/issue12_goals.sh, size {o.size}\n")
        f.write(f"# commit: {o.commit}\n# started: {o.started}\n")
        f.write(f"# load_before: {o.load_before}\n# load_after: {o.load_after}\n")
        for c in machine:
            f.write(f"# {c}\n")
        f.write("# size: rows of the seed's matrix / suite problems, fluid particles of the dam break\n")
        w = csv.writer(f)
        w.writerow(["measurement", "threads", "size", "basis", "value", "goal", "met", "detail"])
        w.writerows(s.rows)
    met = sum(r[6] == "yes" for r in s.rows)
    goals = sum(bool(r[5]) for r in s.rows)
    print(f"wrote {o.csv}: {met} of {goals} goal rows met")


if __name__ == "__main__":
    main()
