#!/usr/bin/python3
"""The pressure jump the liquid particles hold across the impeller's blades: the mean pressure
of the particles within `reach` l0 in front of the blades' faces minus that behind them, over
the blades' radial span and height (standard proportions, 6 blades; the impeller turned by
`revolutions`). A check of whether a wall fit could find a jump at all.

    scripts/tank_blade_jump.py liquid_final.csv L0 REVOLUTIONS [REACH]
"""
import csv
import math
import sys


def main(path, l0, revolutions, reach=1.5):
    T, D = 1.0, 1.0 / 3.0
    rd, L, hb, c = 0.375 * D, 0.25 * D, 0.2 * D, T / 3.0
    turn = 2.0 * math.pi * revolutions
    front, back = [], []
    with open(path) as f:
        for row in csv.DictReader(f):
            x, y, z, p = float(row["x"]), float(row["y"]), float(row["z"]), float(row["pressure"])
            if abs(z - c) > 0.5 * hb:
                continue
            r, phi = math.hypot(x, y), math.atan2(y, x) - turn
            if not (rd - 0.5 * L < r < rd + 0.5 * L):
                continue
            sector = 2.0 * math.pi / 6.0
            a = (phi + 0.5 * sector) % sector - 0.5 * sector  # angle from the nearest blade
            d = r * math.sin(a)  # signed distance from the blade's mid-plane, + ahead
            if 0.0 < d < reach * l0:
                front.append(p)
            elif -reach * l0 < d < 0.0:
                back.append(p)
    mean = lambda v: sum(v) / len(v) if v else float("nan")
    mf, mb = mean(front), mean(back)
    print(f"{path}: front {len(front)} particles mean p {mf:.3f}, behind {len(back)} mean p {mb:.3f}, "
          f"jump {mf - mb:.3f} Pa")


if __name__ == "__main__":
    a = sys.argv[1:]
    main(a[0], float(a[1]), float(a[2]), float(a[3]) if len(a) > 3 else 1.5)
