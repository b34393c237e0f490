"""Timing: formation.so3.log vs scipy's Rotation.as_rotvec on 10⁶ rotation matrices.

A plain timing script, not a test. Run it in the environment scripts/test-python builds:

    python benches/py_log_vs_scipy.py [N]
    FORMATION_THREADS=1 python benches/py_log_vs_scipy.py   # one core, like scipy

Prints the best of several repeats for each, and the speed-up. Both sides start from the
same (N, 3, 3) float64 array of matrices; scipy's time includes ``from_matrix`` (which it
needs to get a ``Rotation`` from matrices), and is also reported for ``as_rotvec`` alone
on a prebuilt ``Rotation``, which is the fairest lower bound for scipy.
"""

import sys
import time

import numpy as np
from scipy.spatial.transform import Rotation

from formation import so3


def best_of(fn, repeats: int = 5, clock=time.perf_counter) -> float:
    times = []
    for _ in range(repeats):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return min(times)


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    rng = np.random.default_rng(7)
    matrices = Rotation.random(n, random_state=rng).as_matrix()
    rot = Rotation.from_matrix(matrices)

    ours = so3.log(matrices)
    theirs = rot.as_rotvec()
    err = np.max(np.abs(ours - theirs))

    t_ours = best_of(lambda: so3.log(matrices))
    t_ours_unchecked = best_of(lambda: so3.log(matrices, check=False))
    t_scipy_full = best_of(lambda: Rotation.from_matrix(matrices).as_rotvec())
    t_scipy_rotvec = best_of(lambda: rot.as_rotvec())

    print(f"N = {n} rotations, best of 5, max |difference| = {err:.2e}")
    print(f"formation.so3.log(R)                      {t_ours * 1e3:9.1f} ms")
    print(f"formation.so3.log(R, check=False)         {t_ours_unchecked * 1e3:9.1f} ms")
    print(f"Rotation.from_matrix(R).as_rotvec()       {t_scipy_full * 1e3:9.1f} ms")
    print(f"Rotation.as_rotvec() (prebuilt Rotation)  {t_scipy_rotvec * 1e3:9.1f} ms")
    print(f"speed-up vs from_matrix + as_rotvec       {t_scipy_full / t_ours:9.1f}x")
    print(f"speed-up vs as_rotvec alone               {t_scipy_rotvec / t_ours:9.1f}x")

    # CPU time of this process: robust to other load on the machine. Run with
    # FORMATION_THREADS=1 to compare one core against scipy's one core.
    c_ours = best_of(lambda: so3.log(matrices), clock=time.process_time)
    c_scipy_full = best_of(lambda: Rotation.from_matrix(matrices).as_rotvec(), clock=time.process_time)
    c_scipy_rotvec = best_of(lambda: rot.as_rotvec(), clock=time.process_time)
    print(f"CPU time: log {c_ours * 1e3:.1f} ms, from_matrix + as_rotvec {c_scipy_full * 1e3:.1f} ms,"
          f" as_rotvec {c_scipy_rotvec * 1e3:.1f} ms")
    print(f"CPU-time speed-up vs from_matrix + as_rotvec  {c_scipy_full / c_ours:9.1f}x")
    print(f"CPU-time speed-up vs as_rotvec alone          {c_scipy_rotvec / c_ours:9.1f}x")


if __name__ == "__main__":
    main()
