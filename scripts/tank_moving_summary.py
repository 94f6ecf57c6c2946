#!/usr/bin/python3
"""The moving run's stability and Np*Re by its two routes, one CSV row per run directory
(session 13: the moving tank with the incremental step keeping theta p^n).

usage: tank_moving_summary.py OUT.csv RUN_DIR [RUN_DIR ...]

Per run (torque.csv, moving.csv, summary.json of `pamg-mps tank`): theta, particles, steps,
revolutions, steady; over the last whole revolution: Np*Re from the impeller's wall fits (mean,
min, max) and through the two control cylinders, (stress route + convective flux) per cylinder and
their mean, the mean dL/dt inside each (the change of the angular momentum over that revolution:
zero for a periodic flow, tank/moving_control.hpp), the convective share; the largest |torque| in
the last revolution over the one before (bounded: about 1), the largest dp_max and p_max, mean and
largest PPE and viscous iterations; the pressure anchor and summary.json's own np_re (session 14:
the cylinders' value, np_re_route) where the run wrote them. Printed too.
"""
import csv
import json
import os
import sys


def last_revolution(rows, end):
    return [r for r in rows if float(r["revolutions"]) > end - 1.0 + 1e-9]


def scene_value(d, key, default):
    for line in open(os.path.join(d, "scene.toml")):
        if line.startswith(key):
            return line.split("=")[1].split("#")[0].strip().strip('"')
    return default


def theta_of(d):
    return float(scene_value(d, "pressure_keep", 1.0))


def summarise(d):
    t = list(csv.DictReader(open(os.path.join(d, "torque.csv"))))
    m = list(csv.DictReader(open(os.path.join(d, "moving.csv"))))
    path = os.path.join(d, "summary.json")
    # A run stopped by an error writes no summary.json (its scene.toml says theta; Re = 1 assumed).
    s = json.load(open(path)) if os.path.exists(path) else {
        "reynolds": 1.0, "particles": "", "steps": len(t), "revolutions": float(t[-1]["revolutions"]),
        "steady": "failed", "pressure_iterations": sum(int(r["pressure_iterations"]) for r in m) / len(m),
        "viscous_iterations": sum(int(r["viscous_iterations"]) for r in m) / len(m), "seconds_per_step": float("nan"),
        "pressure_keep": theta_of(d),
        "incremental_pressure": "incremental_pressure = true" in open(os.path.join(d, "scene.toml")).read()}
    end = float(t[-1]["revolutions"])
    speed = end / float(t[-1]["t"])  # N, rev/s
    per_torque = float(t[-1]["Np"]) / float(t[-1]["torque"]) * s["reynolds"]  # Np Re per N m
    w = last_revolution(t, end)
    wall = [float(r["torque"]) * per_torque for r in w]
    before = [r for r in t if end - 2.0 + 1e-9 < float(r["revolutions"]) <= end - 1.0 + 1e-9]
    growth = (max(abs(float(r["torque"])) for r in w) / max(abs(float(r["torque"])) for r in before)
              if before else float("nan"))
    mw = last_revolution(m, float(m[-1]["revolutions"]))
    anchor = s.get("pressure_anchor") or scene_value(d, "pressure_anchor", "particle")
    out = {"dir": d, "pressure_keep": s.get("pressure_keep", 1.0), "pressure_anchor": anchor,
           "incremental": s.get("incremental_pressure", False), "particles": s["particles"],
           "steps": s["steps"], "revolutions": round(s["revolutions"], 3), "steady": s["steady"],
           "np_re_wall_mean": sum(wall) / len(wall), "np_re_wall_min": min(wall), "np_re_wall_max": max(wall)}
    span = float(mw[-1]["revolutions"]) - float(mw[0]["revolutions"])
    control = []
    for k in ("1", "2"):
        stress = sum(float(r["control_torque_" + k]) for r in mw) / len(mw)
        conv = sum(float(r["convective_" + k]) for r in mw) / len(mw)
        seconds = span / speed  # dL/dt over the window, in N m
        dl = (float(mw[-1]["angular_momentum_" + k]) - float(mw[0]["angular_momentum_" + k])) / seconds if seconds > 0 else 0.0
        out["np_re_control_" + k] = (stress + conv) * per_torque
        out["convective_share_" + k] = conv / (stress + conv)
        out["dLdt_share_" + k] = dl / (stress + conv)
        control.append(out["np_re_control_" + k])
    out["np_re_control"] = sum(control) / 2
    out["torque_growth_last_rev"] = growth
    out["dp_max"] = max(float(r["dp_max"]) for r in m)
    out["dp_max_last_rev"] = max(float(r["dp_max"]) for r in mw)
    out["p_max_last_rev"] = max(float(r["p_max"]) for r in mw)
    out["ppe_iterations_mean"] = s["pressure_iterations"]
    out["ppe_iterations_max"] = max(int(r["pressure_iterations"]) for r in m)
    out["viscous_iterations_mean"] = s["viscous_iterations"]
    out["viscous_iterations_max"] = max(int(r["viscous_iterations"]) for r in m)
    out["seconds_per_step"] = s["seconds_per_step"]
    out["np_re_summary"] = s.get("np_re", float("nan")) if "np_re_route" in s else float("nan")
    return out


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    rows = [summarise(d) for d in sys.argv[2:]]
    with open(sys.argv[1], "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        wr.writeheader()
        for r in rows:
            wr.writerow({k: (f"{v:.5g}" if isinstance(v, float) else v) for k, v in r.items()})
    for r in rows:
        print(", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in r.items()))
