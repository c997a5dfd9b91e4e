"""Planning from Python on the thesis's two-link map: a loop of
``net.plan`` against one ``stragen.plan_many`` call (parallel, the GIL
released) and the core's batch call alone, per query.

Run from the repository root after installing the package::

    python benches/bench_plan_python.py

The map is ``Stragen(seed=0, history_every=0).fit(two_link(seed=0),
40_000)``; 2000 random node pairs; best of 7 (wall clock, 2 cores).
A benchmark, not a test: nothing is asserted.
"""

import time

import numpy as np

import stragen
from stragen import datasets


def best(f, k=7):
    ts = []
    for _ in range(k):
        t = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t)
    return min(ts)


def thesis_map_and_pairs(count=2000):
    """The thesis's two-link map and ``count`` random node pairs on it (also
    ``benches/plan_calls.py``'s)."""
    ds = datasets.two_link(seed=0)
    net = stragen.Stragen(seed=0, history_every=0).fit(ds, 40_000)
    rng = np.random.default_rng(0)
    starts = [int(x) for x in rng.integers(0, net.n_nodes, count)]
    goals = [int(x) for x in rng.integers(0, net.n_nodes, count)]
    return net, starts, goals


def main():
    count = 2000
    net, starts, goals = thesis_map_and_pairs(count)
    n = net.n_nodes
    print(f"map: {n} nodes; {count} random node pairs; per query, best of 7\n")
    print("| method | loop of `net.plan` | `plan_many` | speed-up | core batch alone |")
    print("|---|---:|---:|---:|---:|")
    for method in ("diffusion", "dijkstra", "astar"):
        loop = best(lambda: [net.plan(s, g, method=method) for s, g in zip(starts, goals)])
        many = best(lambda: stragen.plan_many(net, starts, goals, method=method, errors="none"))
        raw = best(lambda: net._model.plan_batch(starts, goals, method, None))
        us = 1e6 / count
        print(f"| {method} | {loop * us:.1f} µs | {many * us:.1f} µs | {loop / many:.2f}x | {raw * us:.1f} µs |")


if __name__ == "__main__":
    main()
