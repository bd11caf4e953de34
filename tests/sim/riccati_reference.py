#!/usr/bin/python3
"""Reference solutions for tests/sim/test_riccati.cpp, test_lqr.cpp and test_zero_order_hold.cpp.

Independent of SLICOT: scipy.linalg.solve_continuous_are / solve_discrete_are (scipy's own
Schur-based solvers, not SB02OD) and scipy.signal.cont2discrete (zero-order hold).

For each fixed system it prints the continuous model (A, B), the weights (Q, R) and the sample
time, then the scipy results. Output, one item a line, matrices column-major:
  system <name>
  scalar <name> <value>
  matrix <name> <rows> <cols> <values...>
  end
Complex vectors are printed as two real matrices <name>_re and <name>_im.

With a FILE argument it instead reads one discrete system from it, in the same "matrix" lines
(Ad, Bd, Q, R), and prints scipy's DARE solution X_dare, the gain K and the poles of Ad - Bd K
for it (tests/sim/test_reconfigured_autopilot.cpp passes the reconfigured autopilot's plant).
"""

import sys

import numpy as np
import scipy.linalg
import scipy.signal

DT_S = 0.125


def systems():
    # 4 states, 2 inputs: two weakly coupled second-order modes, one of them unstable.
    yield "four_state_two_input", dict(
        A=np.array([[0.0, 1.0, 0.0, 0.0],
                    [0.8, -0.3, 0.1, 0.0],
                    [0.0, 0.0, 0.0, 1.0],
                    [0.05, 0.0, -2.0, -0.4]]),
        B=np.array([[0.0, 0.0],
                    [1.0, 0.2],
                    [0.0, 0.0],
                    [-0.3, 1.5]]),
        Q=np.diag([10.0, 1.0, 5.0, 0.5]),
        R=np.diag([0.5, 2.0]))
    # 5 states, 1 input: a chain of integrators with feedback terms (A singular), as an
    # integral-action design has.
    yield "five_state_one_input", dict(
        A=np.array([[0.0, 1.0, 0.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0, 0.0],
                    [0.0, -0.5, -0.2, 1.0, 0.0],
                    [0.0, 0.0, 0.0, -1.0, 1.0],
                    [0.0, 0.0, 0.0, 0.0, -3.0]]),
        B=np.array([[0.0], [0.0], [0.0], [0.0], [3.0]]),
        Q=np.diag([1.0, 0.0, 0.2, 0.0, 0.0]),
        R=np.array([[0.1]]))
    # 3 states, 2 inputs, a full symmetric positive definite Q.
    yield "three_state_full_q", dict(
        A=np.array([[-0.2, 1.3, 0.0],
                    [-1.1, 0.1, 0.7],
                    [0.4, 0.0, 0.3]]),
        B=np.array([[1.0, 0.0],
                    [0.0, 0.5],
                    [0.3, 1.0]]),
        Q=np.array([[4.0, 1.0, -0.5],
                    [1.0, 3.0, 0.2],
                    [-0.5, 0.2, 2.0]]),
        R=np.array([[1.0, 0.3],
                    [0.3, 2.0]]))


def print_matrix(name, m):
    m = np.atleast_2d(np.asarray(m, dtype=float))
    values = " ".join(repr(float(v)) for v in m.flatten(order="F"))
    print(f"matrix {name} {m.shape[0]} {m.shape[1]} {values}")


def main():
    for name, s in systems():
        A, B, Q, R = s["A"], s["B"], s["Q"], s["R"]
        print(f"system {name}")
        print(f"scalar dt_s {DT_S!r}")
        for key in ("A", "B", "Q", "R"):
            print_matrix(key, s[key])
        print_matrix("X_care", scipy.linalg.solve_continuous_are(A, B, Q, R))
        n, m = B.shape
        Ad, Bd, _, _, _ = scipy.signal.cont2discrete(
            (A, B, np.eye(n), np.zeros((n, m))), DT_S, method="zoh")
        print_matrix("Ad", Ad)
        print_matrix("Bd", Bd)
        X = scipy.linalg.solve_discrete_are(Ad, Bd, Q, R)
        print_matrix("X_dare", X)
        K = np.linalg.solve(R + Bd.T @ X @ Bd, Bd.T @ X @ Ad)
        print_matrix("K", K)
        poles = np.linalg.eigvals(Ad - Bd @ K)
        print_matrix("poles_re", poles.real.reshape(-1, 1))
        print_matrix("poles_im", poles.imag.reshape(-1, 1))
        print("end")


def read_matrices(path):
    matrices = {}
    with open(path) as f:
        for line in f:
            words = line.split()
            if not words or words[0] != "matrix":
                continue
            name, rows, cols = words[1], int(words[2]), int(words[3])
            values = np.array([float(v) for v in words[4:4 + rows * cols]])
            matrices[name] = values.reshape((rows, cols), order="F")
    return matrices


def solve_given(path):
    m = read_matrices(path)
    Ad, Bd, Q, R = m["Ad"], m["Bd"], m["Q"], m["R"]
    print("system given")
    X = scipy.linalg.solve_discrete_are(Ad, Bd, Q, R)
    print_matrix("X_dare", X)
    K = np.linalg.solve(R + Bd.T @ X @ Bd, Bd.T @ X @ Ad)
    print_matrix("K", K)
    poles = np.linalg.eigvals(Ad - Bd @ K)
    print_matrix("poles_re", poles.real.reshape(-1, 1))
    print_matrix("poles_im", poles.imag.reshape(-1, 1))
    print("end")


if __name__ == "__main__":
    if len(sys.argv) > 1:
        solve_given(sys.argv[1])
    else:
        main()
