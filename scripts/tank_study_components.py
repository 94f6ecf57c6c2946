#!/usr/bin/python3
"""Is a dumped tank PPE singular by its graph? (docs/tank.md, "The 2×10⁵ study".)

usage: tank_study_components.py SYSTEM.mtx [SYSTEM.mtx ...]

The closed tank's PPE is all-Neumann but for the rows fixed by the caller (the reference
particle: an identity row, no off-diagonal). A group of particles whose rows couple only among
themselves and none of which is fixed has the constant (or its non-symmetric analogue) in its
null space: the system is singular and BiCGSTAB stalls unless the right-hand side happens to
be consistent. This prints, per matrix, the connected components of the graph of A + Aᵀ (fixed
rows taken out), their sizes, and how many rows of each component are fixed rows' neighbours
(a component with none floats). Also the rows whose only off-diagonal entries are tiny
(|a_ij| summed below 1e-8 of the diagonal).
"""
import sys

import numpy as np
import scipy.io
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    for path in sys.argv[1:]:
        A = scipy.io.mmread(path).tocsr()
        n = A.shape[0]
        d = A.diagonal()
        off = A - sp.diags(d)
        offsum = np.asarray(abs(off).sum(axis=1)).ravel()
        fixed = offsum == 0.0
        free = np.flatnonzero(~fixed)
        G = abs(off) + abs(off).T
        G = G[free][:, free]
        k, label = connected_components(G, directed=False)
        sizes = np.bincount(label)
        # A free row anchored by a fixed row: it has an entry in a fixed column.
        anchored = np.asarray(abs(off[free][:, np.flatnonzero(fixed)]).sum(axis=1)).ravel() > 0
        anchors = np.bincount(label, weights=anchored.astype(float), minlength=k)
        floating = [c for c in range(k) if anchors[c] == 0]
        weak = int(np.sum((~fixed) & (offsum < 1e-8 * np.abs(d))))
        print(f"{path}: {n} rows, {A.nnz} nonzeros, {int(fixed.sum())} fixed rows, {k} components of the rest "
              f"(largest {sizes.max()}, sizes of the others: {sorted(sizes[sizes < sizes.max()].tolist())[:20]}), "
              f"{len(floating)} with no fixed neighbour (sizes {sorted(int(sizes[c]) for c in floating)[:20]}), "
              f"{weak} rows with off-diagonals < 1e-8 of the diagonal")


if __name__ == "__main__":
    main()
