#!/usr/bin/python3
"""Tables of the discrete wall force (tank/discrete_wall_force.hpp) beside the control cylinders
and the wall fits, from `pamg-mps tank --torque-balance DIR` outputs (DIR/torque_balance.json).

  scripts/tank_wall_force.py LABEL=DIR/torque_balance.json ...   -> CSV on stdout
Every torque as Np Re (np_re_per_drive_torque); ratios to the outer cylinder (r = 0.31 m).
"""
import json
import sys

COLUMNS = ["label", "cyl_inner", "cyl_outer", "wall_fit", "wall_force", "wf_pressure", "wf_viscous",
           "wf_blade_faces_p", "wf_blade_faces_v", "tank_wall_force", "pairs_pressure", "self_pressure",
           "pairs_viscous", "residue", "difference", "difference_pressure", "frame", "at_wall", "at_wall_frame",
           "np_re_per_kPa_level", "ratio", "ratio_inner", "ratio_difference", "velocity"]


def row(label, path):
    j = json.load(open(path))
    f = j["np_re_per_drive_torque"]
    lm = j["wall_force_liquid_moments"]
    d = j["wall_force_difference"]
    bf = j["wall_force_parts"]["blade faces"]
    c0, c1 = (c * f for c in j["control_torque"])
    wf = j["np_re_wall_force"]
    vals = [label, c0, c1, j["impeller_drive"] * f, wf, j["torque_wall_force_pressure"] * f,
            j["torque_wall_force_viscous"] * f, bf["pressure"] * f, bf["viscous"] * f, j["tank_wall_force"] * f,
            lm["pressure_pairs"] * f, lm["pressure_self"] * f, lm["viscous_pairs"] * f, j["wall_force_residue"] * f,
            d["np_re"], d["pressure"] * f, j["wall_force_frame"]["np_re"], j["wall_force_at_wall"]["np_re"],
            j["wall_force_at_wall"]["np_re_frame"], j["wall_force_drive_per_pressure_level"] * 1e3 * f,
            wf / c1, wf / c0, d["np_re"] / c1, j["wall_force_velocity"]]
    return [v if isinstance(v, str) else f"{v:.4g}" for v in vals]


def main(args, columns=COLUMNS, make_row=row):
    """LABEL=PATH arguments -> the CSV of make_row(LABEL, PATH) under columns (also
    scripts/tank_conservative_table.py's)."""
    print(",".join(columns))
    for a in args:
        label, path = a.split("=", 1)
        print(",".join(make_row(label, path)))


if __name__ == "__main__":
    main(sys.argv[1:])
