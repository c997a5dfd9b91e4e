"""GNG's cost a signal as the map grows: the speed issue's scale benchmark.

Run from the repository root after installing the package::

    python benches/bench_gng_scale.py [--nodes 1000 10000 50000] [--repeats 3]

The data: 1 000 000 random-angle configurations of the two-link arm
(theta1 uniform in [0, 360), theta2 in [0, 330] degrees, links 2.0 and 1.5,
``numpy.random.default_rng(0)``), learned on their effector positions. GNG
with lambda 200, eps_b 0.1, eps_n 0.007, alpha 0.5, beta 0.995, max_age 50
(the thesis's parameters), the history off, stopped at N nodes: (N - 2) * 200
signals. Each figure is the best of ``--repeats`` runs, wall clock of the
whole ``fit`` divided by the signals. The reference the issue names,
Fiser's C GNG with its growing grid (2012), ran at 511-610 ns a signal at
10 000 nodes and 808-927 ns at 50 000 on the issue's machine; it is not
available here (no downloads), so it is quoted, not run.

Not part of the test suite.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import stragen


def data(n: int = 1_000_000, seed: int = 0) -> np.ndarray:
    """Effector positions of ``n`` random-angle two-link configurations."""
    rng = np.random.default_rng(seed)
    t1 = np.radians(rng.uniform(0.0, 360.0, n))
    t2 = np.radians(rng.uniform(0.0, 330.0, n))
    x = 2.0 * np.cos(t1) + 1.5 * np.cos(t1 + t2)
    y = 2.0 * np.sin(t1) + 1.5 * np.sin(t1 + t2)
    return np.column_stack([x, y])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--nodes", type=int, nargs="+", default=[1_000, 10_000, 50_000])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    xy = data()
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    print("| nodes | signals | ns a signal (best of %d) |" % args.repeats)
    print("| ---: | ---: | ---: |")
    first = None
    for n in args.nodes:
        signals = (n - 2) * 200
        best = float("inf")
        for _ in range(args.repeats):
            net = stragen.GNG(lam=200, eps_b=0.1, eps_n=0.007, alpha=0.5, beta=0.995, max_age=50, history_every=0)
            start = time.perf_counter()
            net.fit(xy, signals)
            best = min(best, time.perf_counter() - start)
        per = best / signals * 1e9
        first = first or per
        print(f"| {n} ({net.n_nodes} at the end) | {signals} | {per:.0f} ({per / first:.2f}x the first) |")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
