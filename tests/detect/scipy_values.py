#!/usr/bin/python3
"""Independent reference values for the detect unit tests, computed with scipy.

Usage: scipy_values.py f_isf D1 D2 ALPHA [D1 D2 ALPHA ...]
       scipy_values.py reg_eigvalsh ROWS COLS A11 A12 ... (row-major) R1 ... RCOLS
f_isf prints one upper-alpha F quantile per triple; reg_eigvalsh prints, in descending order, the
eigenvalues (numpy.linalg.eigvalsh) of the correlation matrix of the regularized covariance
np.cov(A) + diag(R^2), i.e. D^-1 (Sigma + diag(R^2)) D^-1 with D = sqrt(diag(Sigma + diag(R^2))).
Both print repr() precision, one value per line.
"""
import sys

import numpy as np
from scipy import stats


def reg_eigvalsh(args):
    rows, cols = int(args[0]), int(args[1])
    values = np.array([float(v) for v in args[2:]])
    if values.size != rows * cols + cols:
        raise SystemExit("reg_eigvalsh: expected ROWS*COLS values and COLS resolutions")
    a = values[:rows * cols].reshape(rows, cols)
    r = values[rows * cols:]
    cov = np.atleast_2d(np.cov(a, rowvar=False, ddof=1)) + np.diag(r ** 2)
    d = np.sqrt(np.diag(cov))
    for v in np.linalg.eigvalsh(cov / np.outer(d, d))[::-1]:
        print(repr(float(v)))
    return 0


def main(argv):
    if len(argv) >= 2 and argv[1] == "reg_eigvalsh":
        return reg_eigvalsh(argv[2:])
    if len(argv) < 2 or argv[1] != "f_isf" or (len(argv) - 2) % 3:
        sys.stderr.write(__doc__)
        return 2
    args = argv[2:]
    for i in range(0, len(args), 3):
        d1, d2, alpha = float(args[i]), float(args[i + 1]), float(args[i + 2])
        print(repr(float(stats.f.isf(alpha, d1, d2))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
