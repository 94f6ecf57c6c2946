#!/usr/bin/python3
"""Tables of the impeller's wall-stress torque by part and by wall-pressure reading, from the
torque_balance.json files that `pamg-mps tank --torque-balance DIR` writes (key
impeller_drive_parts), in Np Re, beside the control cylinders' Np Re.

    scripts/tank_impeller_parts.py LABEL=DIR/torque_balance.json ... > table.txt
    scripts/tank_impeller_parts.py --csv LABEL=... > summary.csv
"""
import json
import sys


def load(path):
    with open(path) as f:
        j = json.load(f)
    k = j["np_re_per_drive_torque"]
    rows = {}
    for fit, parts in j["impeller_drive_parts"].items():
        rows[fit] = {name: (v["pressure"] * k, v["viscous"] * k) for name, v in parts.items()}
    control = [c * k for c in j["control_torque"]]
    return control, rows


def main(args):
    as_csv = args and args[0] == "--csv"
    if as_csv:
        args = args[1:]
        print("label,fit,control_inner,control_outer,wall_total,wall_pressure,wall_viscous,"
              "blade_faces_pressure,blade_faces_viscous,ratio_to_outer_control")
    for arg in args:
        label, path = arg.split("=", 1)
        control, rows = load(path)
        if not as_csv:
            print(f"== {label}: control cylinders Np Re {control[0]:.2f} / {control[1]:.2f}")
        for fit, parts in rows.items():
            p = sum(v[0] for v in parts.values())
            v = sum(v[1] for v in parts.values())
            bf = parts.get("blade faces", (0.0, 0.0))
            if as_csv:
                print(f"{label},{fit},{control[0]:.3f},{control[1]:.3f},{p + v:.3f},{p:.3f},{v:.3f},"
                      f"{bf[0]:.3f},{bf[1]:.3f},{(p + v) / control[1]:.4f}")
                continue
            print(f"  {fit:9s} total {p + v:7.2f} (pressure {p:7.2f}, viscous {v:6.2f}), "
                  f"{(p + v) / control[1]:.3f} of the outer cylinder")
            print("            " + "  ".join(f"{n}: {a:.2f}/{b:.2f}" for n, (a, b) in parts.items()))


if __name__ == "__main__":
    main(sys.argv[1:])
