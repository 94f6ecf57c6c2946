#!/usr/bin/python3
"""Paired per-round differences (branch - main) of seed_solve_ab.csv, by order and label."""
import csv
import statistics as st
import sys

rows = list(csv.DictReader(open(sys.argv[1] if len(sys.argv) > 1 else "seed_solve_ab.csv")))
orders = {}
for first_row, second_row in zip(rows[::2], rows[1::2]):  # the script writes a round's two rows in turn
    g = {first_row["build"]: first_row, second_row["build"]: second_row}
    orders.setdefault(first_row["build"], []).append(g)
allcpu, allwall = [], []
for first, gs in orders.items():
    dc = [float(g["branch"]["solve_cpu_s"]) - float(g["main"]["solve_cpu_s"]) for g in gs]
    dw = [float(g["branch"]["solve_s"]) - float(g["main"]["solve_s"]) for g in gs]
    allcpu += dc
    allwall += dw
    mc = st.median(float(g["main"]["solve_cpu_s"]) for g in gs)
    bc = st.median(float(g["branch"]["solve_cpu_s"]) for g in gs)
    print(f"{first} first, {len(gs)} rounds: solve CPU median main {mc:.3f} branch {bc:.3f} s; "
          f"paired CPU median {st.median(dc):+.3f} s (lower in {sum(d < 0 for d in dc)}), "
          f"paired wall median {st.median(dw):+.3f} s (lower in {sum(d < 0 for d in dw)})")
md5 = {r["x_md5"] for r in rows}
its = {r["iterations"] for r in rows}
print(f"all {len(allcpu)} rounds: paired CPU median {st.median(allcpu):+.3f} s, wall {st.median(allwall):+.3f} s;"
      f" x md5 {sorted(md5)}, iterations {sorted(its)}")
