"""The robust-consensus vertex LMIs (5.20) in CVXPY with Clarabel: the peer of the
`lmi` criterion bench (`cargo bench -p formation-benches --bench lmi`).

Same model (n = 3, four vertices), same program as `design_robust_consensus` solves on
a feasible instance: maximize t - mu (k3 + tr Y) subject to F_k(P, k3) <= -tI at every
vertex, P >= eps I, tr P <= tau, 0 <= k3 <= kappa, [[Y, I], [I, P]] >= 0 (Y >= P^-1),
mu = 1e-3. The time per design covers building the problem and solving it (what a
caller of the Python stack waits for). Prints the median and the quartiles of
`repeats` designs.

Run: python3 benches/lmi_cvxpy.py
"""

import statistics
import sys
import time

import cvxpy as cp
import numpy as np


def chain(a0, a1, a2):
    return np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-a0, -a1, -a2]])


VERTICES = [chain(-0.1, -0.2, 0.5), chain(-0.1, 1.0, 0.5), chain(0.5, -0.2, 0.5), chain(0.5, 1.0, 0.5)]
B = np.array([[0.0], [0.0], [1.0]])
B1 = np.array([[0.0], [0.0], [1.0]])
K1 = 0.3
EPS, TAU, KAPPA, MU = 1e-6, 1e4, 1e4, 1e-3


def vertex_lmi(a, p, k3):
    n = a.shape[0]
    top = a @ p + p @ a.T + K1**2 * (B1 @ B1.T) - k3 * (B @ B.T)
    return cp.bmat([[top, p], [p, -np.eye(n)]])


def design(lambda2):
    n = 3
    p = cp.Variable((n, n), symmetric=True)
    y = cp.Variable((n, n), symmetric=True)
    k3 = cp.Variable()
    t = cp.Variable()
    cons = [vertex_lmi(a, p, k3) << -t * np.eye(2 * n) for a in VERTICES]
    cons += [p >> EPS * np.eye(n), cp.trace(p) <= TAU, k3 >= 0, k3 <= KAPPA]
    cons += [cp.bmat([[y, np.eye(n)], [np.eye(n), p]]) >> 0]
    cp.Problem(cp.Maximize(t - MU * (k3 + cp.trace(y))), cons).solve(solver=cp.CLARABEL)
    return k3.value / lambda2


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    for agents in [6, 1000]:
        lambda2 = 2.0 - 2.0 * np.cos(2.0 * np.pi / agents)
        design(lambda2)  # warm-up: imports, caches
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            k2 = design(lambda2)
            times.append(time.perf_counter() - start)
        q = statistics.quantiles(times, n=4)
        print(
            f"cvxpy+clarabel robust design, ring of {agents}: median {1e3 * statistics.median(times):.2f} ms "
            f"(quartiles {1e3 * q[0]:.2f}–{1e3 * q[2]:.2f} ms), k2 = {k2:.4g}"
        )


if __name__ == "__main__":
    main()
