#!/usr/bin/python3
"""The frozen runs' table of session 16 (quasi_static.pressure_force, docs/history/tank-log.md):
from each run's summary.json, the convergence, the control cylinders, the discrete wall force
(tank/discrete_wall_force.hpp) on the impeller and the tank, and the liquid's own moments.

  scripts/tank_conservative_table.py LABEL=DIR/summary.json ...   -> CSV on stdout
Every torque as Np Re (np_re_wall_force / torque_wall_force converts N m); the ratio is the wall
force's to the outer cylinder (r = 0.31 m).
"""
import json
import sys

import tank_wall_force  # its main: LABEL=PATH arguments to CSV

COLUMNS = ["label", "pressure_force", "pressure_keep", "pressure_anchor", "steps", "stop", "cyl_inner", "cyl_outer",
           "np_re", "wall_force", "wf_pressure", "wf_viscous", "tank_wall_force", "pairs_pressure", "self_pressure",
           "pairs_viscous", "residue", "np_re_per_kPa_level", "ratio", "seconds", "peak_rss_mb"]


def row(label, path):
    j = json.load(open(path))
    f = j["np_re_wall_force"] / j["torque_wall_force"]
    lm = j["wall_force_liquid_moments"]
    c0, c1 = j["np_re_control"]
    wf = j["np_re_wall_force"]
    vals = [label, j.get("pressure_force", "lsmps"), j["pressure_keep"], j["pressure_anchor"], j["steps"],
            j["stop_reason"].replace(",", ";"), c0, c1, j["np_re"], wf, j["torque_wall_force_pressure"] * f,
            j["torque_wall_force_viscous"] * f, j["tank_wall_force"] * f, lm["pressure_pairs"] * f,
            lm["pressure_self"] * f, lm["viscous_pairs"] * f, j["wall_force_residue"] * f,
            j["wall_force_drive_per_pressure_level"] * 1e3 * f, wf / c1, j["seconds"], j["peak_rss_bytes"] / 1e6]
    return [v if isinstance(v, str) else f"{v:.4g}" for v in vals]


if __name__ == "__main__":
    tank_wall_force.main(sys.argv[1:], COLUMNS, row)
