#!/usr/bin/python3
"""A 1D model of the hybrid's diffusion of a sharp interface (docs/history/mixing-log.md, "Why the
hybrid under-mixed"): a step between two particle rows of spacing l0 = 1, diffused by the explicit
Laplacian of a weighted least-squares quadratic fit with the LSMPS weight (1 - r/re)^2, for re =
1.5 (the 3-point stencil), 2.5 and 3.1 l0, against the error function. Prints the row next to the
interface and the mixedness sum c (1 - c) over that of the exact profile."""
from math import erf, sqrt

import numpy as np


def stencil(re):
    r = np.array([k for k in range(-10, 11) if k != 0 and abs(k) < re], float)
    w = (1 - np.abs(r) / re) ** 2
    a = np.stack([r, r**2 / 2], 1)
    coef = np.linalg.solve((a * w[:, None]).T @ a, (a * w[:, None]).T)[1]
    return r.astype(int), coef


def diffuse(st, t, n=64):
    r, cf = st
    x = np.arange(n) - n / 2 + 0.5
    c = (x > 0).astype(float)
    steps = int(t / (0.05 / cf.sum())) + 1
    dt = t / steps
    for _ in range(steps):
        cp = np.concatenate([np.zeros(10), c, np.ones(10)])
        c = c + dt * sum(cf[k] * (cp[10 + np.arange(n) + r[k]] - c) for k in range(len(r)))
    exact = np.array([0.5 * (1 + erf(v / (2 * sqrt(t)))) for v in x])
    return c, exact


def main():
    for t in (0.05, 0.25, 0.5, 1.0, 2.0):
        out = [f"sqrt(D t)/l0 = {sqrt(t):.2f}"]
        for name, re in (("3-point", 1.5), ("re 2.5", 2.5), ("re 3.1", 3.1)):
            c, ex = diffuse(stencil(re), t)
            q = np.sum(c * (1 - c)) / np.sum(ex * (1 - ex))
            out.append(f"{name}: c next to the interface {c[32]:.3f} (exact {ex[32]:.3f}), "
                       f"sum c(1-c) / exact {q:.2f}")
        print(" | ".join(out))


if __name__ == "__main__":
    main()
