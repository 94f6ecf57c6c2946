#!/usr/bin/env python3
"""The ratio of two frozen-rotor marches' control-cylinder torque at equal pseudo-steps (issue 10,
session 12): a run at one angle against a reference run at another, step by step, from their
quasi_static.csv files. At 8.5e3 and 3e4 the ratio at step 20 was within 0.5 % of its converged
value, so a run stopped early still measures the angle's ratio.

    /usr/bin/python3 scripts/tank_angle_ratio.py REF_DIR REF_ANGLE DIR ANGLE [--every N]
"""
import argparse
import csv
import os


def load(d, angle):
    with open(os.path.join(d, "quasi_static.csv"), newline="") as f:
        return {int(r["step"]): 0.5 * (float(r["control_torque_1"]) + float(r["control_torque_2"]))
                for r in csv.DictReader(f) if abs(float(r["angle_deg"]) - angle) < 1e-6}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ref_dir")
    ap.add_argument("ref_angle", type=float)
    ap.add_argument("dir")
    ap.add_argument("angle", type=float)
    ap.add_argument("--every", type=int, default=10)
    a = ap.parse_args()
    ref, run = load(a.ref_dir, a.ref_angle), load(a.dir, a.angle)
    common = sorted(set(ref) & set(run))
    if not common:
        raise SystemExit("no common steps")
    print("step,ref_torque,torque,ratio")
    for n in common:
        if n % a.every == 0 or n == common[-1]:
            print(f"{n},{ref[n]:.6g},{run[n]:.6g},{run[n] / ref[n]:.5f}")


if __name__ == "__main__":
    main()
