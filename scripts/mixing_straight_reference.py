#!/usr/bin/python3
"""The reference of the hybrid's straight-channel checks (docs/history/mixing-log.md,
"Why the hybrid under-mixed"; test_hybrid_shift):
two streams (c = 0 below, 1 above y = w/2) in a straight channel with the parabolic profile
u = 6 U y (1 - y), axial diffusion neglected: u c_x = D c_yy, zero flux at the walls, marched
in x by backward Euler (4000 cells across, 4000 steps; 800 cells agree to 1e-4 up to Pe 1e4).
Prints the outlet's flow-weighted mixing index M = 1 - sigma/sigma0, and M from the profile
sampled at K particle rows y = (m + 1/2)/K (the hybrid's quadrature).
Usage: mixing_straight_reference.py LENGTH PE [PE ...]"""
import sys

import numpy as np
from scipy.linalg import solve_banded


def profile(pe, length, n=4000, nx=4000):
    d, h = 1.0 / pe, 1.0 / n
    y = (np.arange(n) + 0.5) * h
    u = 6 * y * (1 - y)
    c = (y > 0.5).astype(float)
    dx, k = length / nx, d / h**2
    ab = np.zeros((3, n))
    main = u / dx + 2 * k
    main[0] -= k
    main[-1] -= k
    ab[0, 1:], ab[1, :], ab[2, :-1] = -k, main, -k
    for _ in range(nx):
        c = solve_banded((1, 1), ab, u / dx * c)
    return y, c


def mixing_index(y, c):
    w = 6 * y * (1 - y)
    w = w / w.sum()
    cb = (w * c).sum()
    return 1 - np.sqrt((w * (c - cb) ** 2).sum() / (cb * (1 - cb)))


def main():
    length = float(sys.argv[1])
    for pe in map(float, sys.argv[2:]):
        y, c = profile(pe, length)
        rows = {k: mixing_index((np.arange(k) + 0.5) / k, np.interp((np.arange(k) + 0.5) / k, y, c))
                for k in (16, 32)}
        print(f"L = {length:g}, Pe = {pe:g}: M = {mixing_index(y, c):.4f}; "
              f"at 16 rows {rows[16]:.4f}, at 32 rows {rows[32]:.4f}")


if __name__ == "__main__":
    main()
