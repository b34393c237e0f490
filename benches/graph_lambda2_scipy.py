"""Timing: SciPy's eigsh in shift-invert mode for λ₂, on the graphs of benches/graph.rs.

A plain timing script, not a test. It asks the graph_edges example of
formation-consensus for the identical edge lists (same generator, same seed), builds
the Laplacian L = D − A as a SciPy CSC matrix and times

    eigsh(L, k=2, sigma=SIGMA, which="LM")

(SuperLU factorization of L − σI, then ARPACK on its inverse). L itself is singular, so
the shift is a small negative number; the two eigenvalues nearest to it are 0 and λ₂.
The time covers the call only (not reading the file or assembling L), which is what
benches/graph.rs measures too (from the graph to λ₂).

    python benches/graph_lambda2_scipy.py            # needs numpy, scipy and cargo

Run it on the same machine and in the same session as `cargo bench --bench graph`.
BLAS threads are pinned to one, as the Rust side is sequential.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import math  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.sparse as sp  # noqa: E402
from scipy.sparse.linalg import eigsh  # noqa: E402

# Keep in step with benches/graph.rs.
RGG = ("rgg", "10000", "0.0303", "28")
RING = ("ring", "10000")
SIGMA = -1e-3


def edge_list(*args: str) -> str:
    out = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "-p", "formation-consensus",
         "--example", "graph_edges", "--", *args],
        check=True, capture_output=True, text=True,
    )
    for line in out.stderr.strip().splitlines():
        print("   " + line)
    return out.stdout


def laplacian(text: str) -> sp.csc_matrix:
    lines = text.splitlines()
    n, m = map(int, lines[0].split())
    data = np.loadtxt(lines[1:], ndmin=2) if m else np.zeros((0, 3))
    i, j, w = data[:, 0].astype(np.int64), data[:, 1].astype(np.int64), data[:, 2]
    a = sp.coo_matrix((np.r_[w, w], (np.r_[i, j], np.r_[j, i])), shape=(n, n)).tocsr()
    return (sp.diags(np.asarray(a.sum(axis=1)).ravel()) - a).tocsc()


def best_of(fn, repeats: int) -> tuple[float, float, float]:
    times, value = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times)), value


def lambda_2(l: sp.csc_matrix) -> float:
    vals = eigsh(l, k=2, sigma=SIGMA, which="LM", return_eigenvectors=False)
    return float(np.sort(vals)[1])


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    print(f"scipy {scipy.__version__}, numpy {np.__version__}, sigma = {SIGMA}")
    for name, args, exact in [
        ("lambda_2_rgg_10k_deg28", RGG, None),
        # 4 sin²(π/n) = 2 − 2cos(2π/n) without the cancellation of the second form.
        ("lambda_2_ring_10k", RING, 4 * math.sin(math.pi / 10000) ** 2),
    ]:
        l = laplacian(edge_list(*args))
        best, median, value = best_of(lambda: lambda_2(l), repeats)
        line = f"{name}: best {best * 1e3:.1f} ms, median {median * 1e3:.1f} ms, λ₂ = {value:.15e}"
        if exact is not None:
            line += f" (relative error {abs(value - exact) / exact:.1e})"
        print(line)


if __name__ == "__main__":
    main()
