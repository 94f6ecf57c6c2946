#!/usr/bin/python3
"""scripts/tank_compare_solvers.py with a fast Matrix Market reader, for the 2×10⁵ systems
(docs/history/tank-log.md, "The 2×10⁵ study"): scipy 1.10's mmread is pure Python and takes
minutes on a 750 MB file; numpy's loadtxt (C, numpy >= 1.23) reads it in seconds. Same arguments,
same judgement (the true residual recomputed from the returned x), same table and CSV.

usage: tank_study_solvers.py SYSTEMS_DIR [the options of tank_compare_solvers.py]
"""
import os
import sys

import numpy as np
import scipy.io
import scipy.sparse as sp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tank_compare_solvers  # noqa: E402


def mmread_fast(path):
    """Real general Matrix Market: coordinate -> CSR-convertible COO, array -> dense column."""
    with open(path) as f:
        banner = f.readline().split()
        skip = 1
        line = f.readline()
        while line.startswith("%"):
            skip += 1
            line = f.readline()
        dims = [int(v) for v in line.split()]
        skip += 1
    if len(banner) < 5 or banner[2] not in ("coordinate", "array") or banner[3] != "real" or banner[4] != "general":
        return scipy.io.mmread(path)  # anything else: scipy's reader
    data = np.loadtxt(path, skiprows=skip, ndmin=2 if banner[2] == "coordinate" else 1)
    if banner[2] == "array":
        return data.reshape(dims[1], dims[0]).T  # column-major
    rows, cols, vals = data[:, 0].astype(np.int64) - 1, data[:, 1].astype(np.int64) - 1, data[:, 2]
    return sp.coo_matrix((vals, (rows, cols)), shape=(dims[0], dims[1]))


if __name__ == "__main__":
    scipy.io.mmread = mmread_fast
    tank_compare_solvers.main()
