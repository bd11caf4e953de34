#!/usr/bin/python3
"""Independent reference values for the detect unit tests, computed with scipy.

Usage: scipy_values.py f_isf D1 D2 ALPHA [D1 D2 ALPHA ...]
Prints one upper-alpha F quantile per triple, repr() precision, one per line.
"""
import sys

from scipy import stats


def main(argv):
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
