#!/usr/bin/python3
"""Independent numpy/scipy reference of the block T^2 detector (paper Eqs. 1-7).

Written from the paper, not from the C++: numpy.linalg.svd for Eq. (2), scipy.stats.f.isf for
Eq. (7). Reads the same CSV files as `subfdc monitor` and prints a JSON document:
  {"blocks": [{"first_sample", "last_sample", "groups": [{"name", "status", "n_var", "threshold",
   "t2_sum", "row_t2"}]}]}
Policies mirrored from detect/README.md: the sample standard deviation (ddof=1) floored per
column, a column of identical values having exactly that mean and zero deviation; a zero divisor -> status "zero_variance"; n_var above the numerical rank (numpy's
matrix_rank tolerance) -> "rank_deficient"; T2_i floored at the smallest normal double inside ln.
With --resolution COL=R (the measurement-resolution regularization, detect/README.md) a group with
some R > 0 uses the covariance Sigma + diag(R^2): scale max(sqrt(sd^2 + R^2), floor), and the
principal components from numpy.linalg.eigh of that covariance divided by outer(scale, scale)
(formed explicitly here; the C++ uses the SVD of an augmented matrix instead); the rank rule is
applied to the square roots of the eigenvalues with the augmented row count n_obsv + n_meas.

Usage: t2_reference.py --basis B --data D --group NAME=CLASS:c1,c2 [...] --n-obsv N --alpha A
       (--n-var K | --n-var-from FILE.json) [--std-floor COL=V ...] [--resolution COL=V ...]
       [--first-block-start R]
--n-var-from takes n_var per block and group from a `subfdc monitor --format json` document
(parallel analysis draws its random matrices from subfdc's own generator, which this script does
not reimplement); everything else is recomputed.
"""
import argparse
import json
import sys

import numpy as np
from scipy import stats


def parse_args(argv):
    p = argparse.ArgumentParser()
    p.add_argument("--basis", required=True)
    p.add_argument("--data", required=True)
    p.add_argument("--group", action="append", required=True)
    p.add_argument("--n-obsv", type=int, required=True)
    p.add_argument("--alpha", type=float, required=True)
    p.add_argument("--n-var", type=int)
    p.add_argument("--n-var-from")
    p.add_argument("--std-floor", action="append", default=[])
    p.add_argument("--resolution", action="append", default=[])
    p.add_argument("--first-block-start", type=int, default=0)
    return p.parse_args(argv)


def read_csv(path):
    with open(path) as f:
        header = [h.strip() for h in f.readline().split(",")]
    values = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: values[:, j] for j, name in enumerate(header)}


def summary_threshold(n_var, n_obsv, alpha):
    f_alpha = stats.f.isf(alpha, n_var, n_obsv - n_var)
    t2 = n_var * (n_obsv - 1) * (n_obsv + 1) / (n_obsv * (n_obsv - n_var)) * f_alpha
    return n_obsv * np.log(t2)


def regularized_pca(a, mean, sd, res, floor, n_obsv):
    """Scale and eigen-decomposition of the covariance Sigma + diag(res^2); None if a scale is 0."""
    scale = np.maximum(np.sqrt(sd ** 2 + res ** 2), floor)
    if np.any(scale == 0.0):
        return None
    centred = a - mean
    cov = centred.T @ centred / (n_obsv - 1) + np.diag(res ** 2)
    w, vecs = np.linalg.eigh(cov / np.outer(scale, scale))
    order = np.argsort(w)[::-1]
    s = np.sqrt(np.maximum(w[order], 0.0))
    return scale, s, vecs[:, order].T, a.shape[0] + a.shape[1]


def group_block(a, x, floor, res, n_var, n_obsv, alpha):
    # n_var = 0: parallel analysis could not run (zero-variance block), threshold unknown.
    threshold = float(summary_threshold(n_var, n_obsv, alpha)) if n_var else None
    out = {"n_var": n_var, "threshold": threshold}
    constant = np.ptp(a, axis=0) == 0.0
    mean = np.where(constant, a[0], a.mean(axis=0))
    sd = np.where(constant, 0.0, a.std(axis=0, ddof=1))
    if np.any(res > 0.0):
        pca = regularized_pca(a, mean, sd, res, floor, n_obsv)
        if pca is None:
            return dict(out, status="zero_variance", t2_sum=None, row_t2=[])
        scale, s, vt, rows = pca
    else:
        scale = np.maximum(sd, floor)
        if np.any(scale == 0.0):
            return dict(out, status="zero_variance", t2_sum=None, row_t2=[])
        a_scaled = (a - mean) / scale
        _, s, vt = np.linalg.svd(a_scaled / np.sqrt(n_obsv - 1), full_matrices=False)
        rows = a.shape[0]
    tol = max(rows, a.shape[1]) * np.finfo(float).eps * s[0]
    if n_var > int(np.sum(s > tol)):
        return dict(out, status="rank_deficient", t2_sum=None, row_t2=[])
    p = vt[:n_var].T
    x_scaled = (x - mean) / scale
    # Eq. (4) literally: x^T P (Sigma^2)^-1 P^T x.
    m = p @ np.diag(1.0 / s[:n_var] ** 2) @ p.T
    t2 = np.einsum("ij,jk,ik->i", x_scaled, m, x_scaled)
    t2_sum = float(np.sum(np.log(np.maximum(t2, np.finfo(float).tiny))))
    return dict(out, status="ok", t2_sum=t2_sum, row_t2=[float(v) for v in t2])


def main(argv):
    args = parse_args(argv)
    basis, data = read_csv(args.basis), read_csv(args.data)
    groups = []
    for spec in args.group:
        name, rest = spec.split("=", 1)
        _, cols = rest.split(":", 1)
        groups.append((name, cols.split(",")))
    floors, resolutions = {}, {}
    for spec in args.std_floor:
        col, value = spec.rsplit("=", 1)
        floors[col] = float(value)
    for spec in args.resolution:
        col, value = spec.rsplit("=", 1)
        resolutions[col] = float(value)
    given = None
    if args.n_var_from:
        with open(args.n_var_from) as f:
            given = [[g["n_var"] for g in b["groups"]] for b in json.load(f)["blocks"]]
    n_rows = len(next(iter(basis.values())))
    n = args.n_obsv
    blocks = []
    start = args.first_block_start
    while start + n <= n_rows:
        rows = slice(start, start + n)
        result = {"first_sample": start, "last_sample": start + n - 1, "groups": []}
        for g, (name, cols) in enumerate(groups):
            a = np.column_stack([basis[c][rows] for c in cols])
            x = np.column_stack([data[c][rows] for c in cols])
            floor = np.array([floors.get(c, 0.0) for c in cols])
            res = np.array([resolutions.get(c, 0.0) for c in cols])
            n_var = given[len(blocks)][g] if given else args.n_var
            result["groups"].append(dict(group_block(a, x, floor, res, n_var, n, args.alpha), name=name))
        blocks.append(result)
        start += n
    json.dump({"blocks": blocks}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
