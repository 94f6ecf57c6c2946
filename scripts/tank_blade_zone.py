#!/usr/bin/python3
"""How many liquid particles sit next to the impeller's blades, frame by frame, and where the
ones that leave go (issue 10, session 14). Reads a moving run's VTU frames (liquid_NNNN.vtu,
written after step NNNN and the impeller's turn; output.vtu_per_revolution = 1000 writes every
step) and counts the particles within 1 l0 and 2 l0 of a blade (distance to the blade's box,
standard proportions of scenes/tank.toml), split into in front (the side the blade moves
towards), behind, and beyond the blade's tip/root/top/bottom ("edge"). `uniform` is what a
uniform liquid of spacing l0 would hold there (the zone's liquid volume / l0^3, Monte Carlo, the
disk and hub taken out). For the particles on a blade's face (front or behind, within 1 l0) at
frame n that are not on a face at frame n+1 it reports how many (`face_left`), how many of those
are beyond the blade's edges (`to_edge`) or more than 1 l0 from it (`to_far`), and their mean
move in the blade's frame over the step (dr radial, |dz| vertical, dw ahead of the blade, in l0;
`dw_behind` the mean dw of those that were behind it). Particle order is the run's (the solver keeps it), so the ids follow the particles.

    scripts/tank_blade_zone.py RUN_DIR L0 STEPS_PER_REVOLUTION [--speed N] > zone.csv
"""
import glob
import math
import os
import random
import re
import struct
import sys

T, D = 1.0, 1.0 / 3.0
RD, L, HB, TB, C = 0.375 * D, 0.25 * D, 0.2 * D, 0.02 * D, T / 3.0
DISK_R, DISK_T = 0.375 * D, 0.02 * D
HUB_R, HUB_H = 0.125 * D, 0.25 * D
BLADES = 6


def read_vtu(path):
    """Positions of a pamg VTU (appended raw, UInt64 headers, Float64 positions first)."""
    data = open(path, "rb").read()
    n = int(re.search(rb'NumberOfPoints="(\d+)"', data).group(1))
    off = int(re.search(rb'Name="position"[^>]*offset="(\d+)"', data).group(1))
    start = data.index(b"_", data.index(b"<AppendedData")) + 1 + off
    size = struct.unpack_from("<Q", data, start)[0]
    vals = struct.unpack_from("<%dd" % (size // 8), data, start + 8)
    assert len(vals) == 3 * n
    return [vals[3 * i:3 * i + 3] for i in range(n)]


def blade_frame(p, angle):
    """(blade index, s radial along the blade, w ahead of its mid-plane, z) of the nearest blade."""
    x, y, z = p
    phi = math.atan2(y, x) - angle
    sector = 2.0 * math.pi / BLADES
    k = round(phi / sector)
    a = phi - k * sector
    r = math.hypot(x, y)
    return k % BLADES, r * math.cos(a), r * math.sin(a), z


def blade_distance(s, w, z):
    ds = max(RD - 0.5 * L - s, 0.0, s - RD - 0.5 * L)
    dw = max(abs(w) - 0.5 * TB, 0.0)
    dz = max(abs(z - C) - 0.5 * HB, 0.0)
    return math.sqrt(ds * ds + dw * dw + dz * dz), ds, dz


def in_solid(p):
    r = math.hypot(p[0], p[1])
    if r < DISK_R and abs(p[2] - C) < 0.5 * DISK_T:
        return True
    if r < HUB_R and abs(p[2] - C) < 0.5 * HUB_H:
        return True
    return False


def classify(p, angle, l0):
    _, s, w, z = blade_frame(p, angle)
    d, ds, dz = blade_distance(s, w, z)
    side = "edge" if (ds > 0.0 or dz > 0.0) else ("front" if w > 0.0 else "behind")
    return d / l0, side, s, w, z


def uniform_counts(l0, samples=400000, seed=1):
    rng = random.Random(seed)
    box = (RD + 0.5 * L + 2 * l0, 0.5 * HB + 2 * l0)
    vol = (2 * box[0]) ** 2 * (2 * box[1])
    hits = {1: 0, 2: 0}
    for _ in range(samples):
        p = (rng.uniform(-box[0], box[0]), rng.uniform(-box[0], box[0]), C + rng.uniform(-box[1], box[1]))
        if in_solid(p):
            continue
        _, s, w, z = blade_frame(p, 0.0)
        if abs(w) < 0.5 * TB and abs(s - RD) < 0.5 * L and abs(z - C) < 0.5 * HB:
            continue
        d = blade_distance(s, w, z)[0] / l0
        for k in hits:
            if d < k:
                hits[k] += 1
    return {k: v / samples * vol / l0 ** 3 for k, v in hits.items()}


def main(run, l0, steps_per_rev, speed=1.0):
    frames = sorted(glob.glob(os.path.join(run, "liquid_[0-9]*.vtu")))
    uni = uniform_counts(l0)
    print(f"# uniform liquid: {uni[1]:.1f} within 1 l0, {uni[2]:.1f} within 2 l0 of the 6 blades", file=sys.stderr)
    print("step,revolutions,within_1,front_1,behind_1,edge_1,within_2,front_2,behind_2,edge_2,uniform_1,uniform_2,"
          "face_left,to_edge,to_far,dr_mean,dz_abs_mean,dw_mean,dw_behind")
    prev = None
    for f in frames:
        n = int(re.search(r"liquid_(\d+)\.vtu", f).group(1))
        angle = 2.0 * math.pi * speed * n / (steps_per_rev * speed)  # the turn after step n
        x = read_vtu(f)
        cls = [classify(p, angle, l0) for p in x]
        cnt = {}
        for k in (1, 2):
            sel = [c for c in cls if c[0] < k]
            cnt[k] = (len(sel), sum(c[1] == "front" for c in sel), sum(c[1] == "behind" for c in sel),
                      sum(c[1] == "edge" for c in sel))
        left = []
        if prev is not None and len(prev) == len(cls):
            for a, b in zip(prev, cls):
                if a[0] < 1.0 and a[1] != "edge" and not (b[0] < 1.0 and b[1] != "edge"):
                    left.append((b[0] >= 1.0, (b[2] - a[2]) / l0, abs(b[4] - a[4]) / l0, (b[3] - a[3]) / l0, a[1]))
        mean = lambda v: sum(v) / len(v) if v else float("nan")
        print(f"{n},{n / steps_per_rev:.4f},{','.join(map(str, cnt[1]))},{','.join(map(str, cnt[2]))},"
              f"{uni[1]:.1f},{uni[2]:.1f},{len(left)},{sum(not l[0] for l in left)},{sum(l[0] for l in left)},"
              f"{mean([l[1] for l in left]):.2f},{mean([l[2] for l in left]):.2f},{mean([l[3] for l in left]):.2f},"
              f"{mean([l[3] for l in left if l[4] == 'behind']):.2f}")
        prev = cls


if __name__ == "__main__":
    a = sys.argv[1:]
    main(a[0], float(a[1]), int(a[2]))
