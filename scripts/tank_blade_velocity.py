#!/usr/bin/python3
"""How fast the liquid next to the impeller's blades turns (issue 10, session 14): per VTU frame of
a moving run, the particles within 1 l0 and 1-2 l0 of a blade (in front, behind, beyond its
edges; scripts/tank_blade_zone.py's zones) and their mean u_theta / (Omega r) (1: turning with
the blade; N = 1 rev/s as scenes/tank.toml).

    scripts/tank_blade_velocity.py RUN_DIR L0 STEPS_PER_REVOLUTION [FIRST_FRAME] > velocity.txt
    scripts/tank_blade_velocity.py FIELD.csv L0 --angle RADIANS > velocity.txt

The second form reads one liquid_final.csv (x, y, z, vx, vy, vz, as pamg's write_csv) with the
impeller at that angle: a quasi-static run's field (its angle: quasi_static.first_angle's).
"""
import csv
import glob
import importlib.util
import math
import os
import re
import struct
import sys

_spec = importlib.util.spec_from_file_location("zone", os.path.join(os.path.dirname(__file__), "tank_blade_zone.py"))
zone = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(zone)


def read_array(path, name):
    data = open(path, "rb").read()
    off = int(re.search(rb'Name="%s"[^>]*offset="(\d+)"' % name.encode(), data).group(1))
    start = data.index(b"_", data.index(b"<AppendedData")) + 1 + off
    size = struct.unpack_from("<Q", data, start)[0]
    v = struct.unpack_from("<%dd" % (size // 8), data, start + 8)
    return [v[3 * i:3 * i + 3] for i in range(len(v) // 3)]


def zones(label, angle, l0, x, v, speed=1.0):
    acc = {}
    for p, u in zip(x, v):
        d, side, _, _, _ = zone.classify(p, angle, l0)
        if d >= 2.0 or math.hypot(p[0], p[1]) == 0.0:  # the axis: no u_theta
            continue
        r = math.hypot(p[0], p[1])
        ut = (-p[1] * u[0] + p[0] * u[1]) / r
        acc.setdefault((side, 1 if d < 1.0 else 2), []).append(ut / (2.0 * math.pi * speed * r))
    print(label, " ".join(f"{k[0]}<{k[1]}:{len(v)} {sum(v) / len(v):.2f}" for k, v in sorted(acc.items())))


def main(run, l0, steps_per_rev, first=0):
    print("# frame  zone<reach_l0:particles mean_u_theta/(Omega r)")
    for f in sorted(glob.glob(os.path.join(run, "liquid_[0-9]*.vtu")))[first:]:
        n = int(re.search(r"liquid_(\d+)\.vtu", f).group(1))
        zones(n, 2.0 * math.pi * n / steps_per_rev, l0, read_array(f, "position"), read_array(f, "velocity"))


def main_csv(path, l0, angle):
    x, v = [], []
    with open(path) as f:
        for row in csv.DictReader(f):
            x.append(tuple(float(row[k]) for k in ("x", "y", "z")))
            v.append(tuple(float(row[k]) for k in ("vx", "vy", "vz")))
    print("# field  zone<reach_l0:particles mean_u_theta/(Omega r)")
    zones(os.path.basename(path), angle, l0, x, v)


if __name__ == "__main__":
    a = sys.argv[1:]
    if a[0].endswith(".csv"):
        main_csv(a[0], float(a[1]), float(a[3]) if len(a) > 3 and a[2] == "--angle" else 0.0)
    else:
        main(a[0], float(a[1]), int(a[2]), int(a[3]) if len(a) > 3 else 0)
