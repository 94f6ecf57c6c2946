#!/usr/bin/python3
"""Mean azimuthal velocity of the liquid next to the tank's side wall, between the baffles, in
bands of the distance to the wall (docs/tank.md, session 11: the side wall's fitted torque had
the wrong sign). Usage: tank_side_wall_layer.py liquid_final_predicted.csv L0 [R] [BAFFLES]
(L0 the spacing from summary.json, R the tank radius, default 0.5 m, BAFFLES default 4; particles
closer than L0 to a baffle's plane are left out)."""
import csv
import math
import sys

path, l0 = sys.argv[1], float(sys.argv[2])
R = float(sys.argv[3]) if len(sys.argv) > 3 else 0.5
baffles = int(sys.argv[4]) if len(sys.argv) > 4 else 4
bands = {}
for r in csv.DictReader(open(path)):
    x, y = float(r['x']), float(r['y'])
    vx, vy = float(r['vx']), float(r['vy'])
    rr, th = math.hypot(x, y), math.atan2(y, x)
    gap = min(abs(((th - 2 * math.pi * k / baffles + math.pi) % (2 * math.pi)) - math.pi) for k in range(baffles))
    if gap * rr < l0:
        continue
    b = int((R - rr) / (0.5 * l0))
    if b > 7:
        continue
    s = bands.setdefault(b, [0, 0.0, 0])
    s[0] += 1
    ut = (-y * vx + x * vy) / rr
    s[1] += ut
    s[2] += ut < 0
for b in sorted(bands):
    n, su, neg = bands[b]
    print(f"{0.5 * b:.1f}-{0.5 * (b + 1):.1f} l0 from the side wall: {n} particles, mean u_theta {su / n:+.4e} m/s, "
          f"{neg} with u_theta < 0")
